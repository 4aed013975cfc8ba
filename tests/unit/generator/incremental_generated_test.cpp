// The incremental update on generated capture (st_isomap_update, the global vocabulary's
// first pass): sessions segmented by KCS, the first ones embedded and kept, one session
// appended and updated. Designed rolls (tests/unit/manifold) did not show what this data
// did: a tightness slack of 2^-22 missed vertices whose shortest paths were lost and left
// geodesics up to 7 % short (engine/manifold/incremental.cpp, kTight).

#include <gtest/gtest.h>

#include <cstdio>

#include "engine/manifold/st_isomap_update.hpp"
#include "tests/unit/generator/generated_session.hpp"

namespace mv {
namespace {

TEST(IncrementalOnGeneratedCapture, AnAppendedSessionAgreesWithAFullRun) {
  GeneratorOptions o;
  o.sessions = 21;  // perf/global_append.sh's quick look: 20 sessions and one appended
  std::vector<test::GeneratedSession> sessions;
  for (int s = 0; s < o.sessions; ++s) sessions.push_back(test::segment_generated(o, SegmenterKind::kKcs, s));
  // All sessions' segments in order, a sequence break at every session (as the global pass).
  Eigen::Index rows = 0;
  for (const auto& g : sessions) rows += g.set.vectors.rows();
  PointMatrix points(rows, sessions[0].set.vectors.cols());
  std::vector<Eigen::Index> starts;
  rows = 0;
  for (const auto& g : sessions) {
    if (rows > 0) starts.push_back(rows);
    points.middleRows(rows, g.set.vectors.rows()) = g.set.vectors.cast<double>();
    rows += g.set.vectors.rows();
  }
  const Eigen::Index n_old = rows - sessions.back().set.vectors.rows();
  const VocabularyOptions defaults;
  StIsomapOptions options = defaults.primitive_embedding;
  options.residual_variance = false;
  std::vector<Eigen::Index> old_starts(starts.begin(), starts.end() - 1);
  MemoryGeodesicStore old_store(n_old), updated_store(rows), full_store(rows);
  const StIsomapResult before = st_isomap_keeping(points.topRows(n_old), old_starts, options, old_store);
  ASSERT_EQ(before.summary.status, StIsomapStatus::ok) << before.summary.message;
  const StIsomapResult updated =
      st_isomap_update(points, starts, options, {&old_store, before.embedding}, updated_store);
  const StIsomapResult full = st_isomap_keeping(points, starts, options, full_store);
  ASSERT_EQ(updated.summary.status, StIsomapStatus::ok) << updated.summary.message;
  const Eigen::ArrayXXd truth = full_store.matrix().cast<double>().array();
  const Eigen::ArrayXXd error = (updated_store.matrix().cast<double>().array() - truth).abs() / truth.max(1e-30);
  const double embedding = (updated.embedding - full.embedding).norm() / full.embedding.norm();
  std::printf("[ incremental, generated ] %lld + %lld segments: geodesics max rel %.2e, embedding rel %.2e\n",
              static_cast<long long>(n_old), static_cast<long long>(rows - n_old), error.maxCoeff(), embedding);
  EXPECT_LT(error.maxCoeff(), 1.2e-6);
  EXPECT_LT(embedding, 1e-6);
}

}  // namespace
}  // namespace mv
