// SHA-256 against the FIPS 180-2 test vectors, and the file digest against the in-memory one.

#include "io/archive/sha256.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/motion/parse_error.hpp"

namespace mv::io {
namespace {

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, FileDigestMatchesBytesAcrossBlockBoundaries) {
  const std::filesystem::path dir = std::filesystem::path(MV_TEST_TMP_DIR) / "sha256";
  std::filesystem::create_directories(dir);
  std::string bytes((std::size_t{1} << 20) + 17, '\0');  // one full 1 MiB block and a tail
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 131) % 251);
  { std::ofstream(dir / "data.bin", std::ios::binary) << bytes; }
  EXPECT_EQ(sha256_file((dir / "data.bin").string()), sha256_hex(bytes));
  // One changed byte changes the digest (what makes the kill test's copies distinct).
  bytes[bytes.size() - 1] ^= 1;
  EXPECT_NE(sha256_file((dir / "data.bin").string()), sha256_hex(bytes));
  EXPECT_THROW(sha256_file((dir / "missing.bin").string()), ParseError);
}

}  // namespace
}  // namespace mv::io
