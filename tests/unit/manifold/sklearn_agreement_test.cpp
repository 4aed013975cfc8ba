// Agreement with scikit-learn's Isomap (an independent implementation): in spatial mode
// the embedding equals Isomap(n_neighbors=k, path_method="D", eigen_solver="dense") up to
// an orthogonal transform, to 1e-6 of the embedding's extent. The fixtures in
// tests/data/isomap come from tests/tools/make_isomap_fixtures.py; the live test reruns
// that script (Debian's /usr/bin/python3 with python3-sklearn) and compares afresh.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/manifold/st_isomap.hpp"
#include "tests/unit/manifold/test_support.hpp"

namespace mv {
namespace {

struct Case {
  std::string name;
  int k = 0;
  int dims = 0;
  bool join = false;
};

std::vector<Case> read_cases(const std::string& dir) {
  std::ifstream in(dir + "/cases.csv");
  std::vector<Case> cases;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    Case c;
    std::string field;
    std::getline(ss, c.name, ',');
    std::getline(ss, field, ',');
    c.k = std::stoi(field);
    std::getline(ss, field, ',');
    c.dims = std::stoi(field);
    std::getline(ss, field, ',');
    c.join = field == "1";
    cases.push_back(c);
  }
  return cases;
}

void expect_agreement(const std::string& dir) {
  const std::vector<Case> cases = read_cases(dir);
  ASSERT_GE(cases.size(), 4u) << "no cases in " << dir;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const PointMatrix points = test::read_csv(dir + "/" + c.name + ".points.csv");
    const Eigen::MatrixXd reference = test::read_csv(dir + "/" + c.name + ".sklearn.csv");
    StIsomapOptions o;
    o.mode = EmbeddingMode::spatial;
    o.k = c.k;
    o.dims = c.dims;
    o.join_components = c.join;
    const StIsomapResult r = st_isomap(points, {}, o);
    ASSERT_EQ(r.summary.status, StIsomapStatus::ok) << r.summary.message;
    if (c.join) {
      EXPECT_GT(r.summary.joining_links, 0);
    }
    ASSERT_EQ(r.embedding.rows(), reference.rows());
    ASSERT_EQ(r.embedding.cols(), reference.cols());
    const Eigen::MatrixXd aligned = test::procrustes_align(r.embedding, reference);
    const double error = (aligned - reference).cwiseAbs().maxCoeff();
    ::testing::Test::RecordProperty(c.name + "_relative_error",
                                    ::testing::PrintToString(error / test::extent(reference)));
    EXPECT_LE(error, 1e-6 * test::extent(reference))
        << "max abs difference " << error << ", extent " << test::extent(reference);
  }
}

TEST(SklearnAgreement, SpatialModeMatchesTheCommittedFixtures) {
  expect_agreement(std::string(MV_TEST_DATA_DIR) + "/isomap");
}

TEST(SklearnAgreement, SpatialModeMatchesScikitLearnLive) {
  const std::filesystem::path python = "/usr/bin/python3";
  if (!std::filesystem::exists(python)) GTEST_SKIP() << "no /usr/bin/python3";
  const std::string out = std::string(MV_TEST_TMP_DIR) + "/isomap_live";
  std::filesystem::create_directories(out);
  const std::string script =
      std::filesystem::path(MV_TEST_DATA_DIR).parent_path().string() + "/tools/make_isomap_fixtures.py";
  const std::string command = python.string() + " '" + script + "' --out '" + out + "' 2>/dev/null";
  const int status = std::system(command.c_str());
  if (WIFEXITED(status) && WEXITSTATUS(status) == 77) {
    GTEST_SKIP() << "python3-sklearn is not installed";
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  expect_agreement(out);
}

}  // namespace
}  // namespace mv
