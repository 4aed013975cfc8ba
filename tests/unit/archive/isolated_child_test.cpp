// run_in_child (io/archive/internal/isolated_child.hpp): records arrive in order and whole,
// a child that dies is told apart from one that finished, and what it sent before dying is kept.

#include "io/archive/internal/isolated_child.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mv::io::internal {
namespace {

using Records = std::vector<std::pair<char, std::string>>;

ChildEnd run(const std::function<void(RecordWriter&)>& work, Records& records) {
  return run_in_child(work, [&](char kind, std::string payload) { records.emplace_back(kind, std::move(payload)); });
}

TEST(IsolatedChild, RecordsArriveInOrderAndWhole) {
  Records records;
  const std::string big(200000, 'x');  // larger than a pipe's buffer: the parent must read as it goes
  const ChildEnd end = run(
      [&](RecordWriter& out) {
        out.write('A', "first");
        out.write('B', "");
        out.write('C', big);
        out.write('A', std::string("nul\0inside", 10));
      },
      records);
  EXPECT_TRUE(end.clean) << end.how;
  EXPECT_TRUE(end.how.empty());
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(records[0], std::make_pair('A', std::string("first")));
  EXPECT_EQ(records[1], std::make_pair('B', std::string()));
  EXPECT_EQ(records[2].second, big);
  EXPECT_EQ(records[3].second, std::string("nul\0inside", 10));
}

TEST(IsolatedChild, ACrashKeepsWhatWasSentBeforeIt) {
  Records records;
  const ChildEnd end = run(
      [](RecordWriter& out) {
        out.write('L', "/one");
        out.write('L', "/two");
        std::raise(SIGSEGV);
        out.write('L', "/never");
      },
      records);
  EXPECT_FALSE(end.clean);
  EXPECT_NE(end.how.find("signal " + std::to_string(SIGSEGV)), std::string::npos) << end.how;
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[1].second, "/two");
}

TEST(IsolatedChild, AnExceptionOrANonZeroExitIsNotClean) {
  Records records;
  const ChildEnd thrown = run([](RecordWriter&) { throw std::runtime_error("no"); }, records);
  EXPECT_FALSE(thrown.clean);
  EXPECT_EQ(thrown.how, "exited with status 3");
  const ChildEnd exited = run([](RecordWriter&) { std::_Exit(7); }, records);
  EXPECT_FALSE(exited.clean);
  EXPECT_EQ(exited.how, "exited with status 7");
  EXPECT_TRUE(records.empty());
}

TEST(IsolatedChild, TheChildsWritesStayInTheChild) {
  int value = 1;
  Records records;
  EXPECT_TRUE(run([&](RecordWriter&) { value = 2; }, records).clean);
  EXPECT_EQ(value, 1);
}

}  // namespace
}  // namespace mv::io::internal
