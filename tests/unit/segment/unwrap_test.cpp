#include "engine/segment/unwrap.hpp"

#include <gtest/gtest.h>

namespace mv {
namespace {

TEST(UnwrapDegrees, RemovesJumpsAcross180) {
  Eigen::MatrixXd a(6, 2);
  // Column 0 turns steadily through +180 (written wrapped); column 1 crosses -180 and back.
  a << 170, -170, 178, -178, -176, 176, -168, 168, -160, 178, -150, -176;
  unwrap_degrees(a);
  const double expect0[] = {170, 178, 184, 192, 200, 210};
  const double expect1[] = {-170, -178, -184, -192, -182, -176};
  for (int r = 0; r < 6; ++r) {
    EXPECT_DOUBLE_EQ(a(r, 0), expect0[r]);
    EXPECT_DOUBLE_EQ(a(r, 1), expect1[r]);
  }
}

TEST(UnwrapDegrees, LeavesContinuousAnglesAlone) {
  Eigen::MatrixXd a(4, 1);
  a << 10, 100, 179, 250;  // steps below 180 are kept, even if large
  const Eigen::MatrixXd before = a;
  unwrap_degrees(a);
  EXPECT_EQ(a, before);
}

}  // namespace
}  // namespace mv
