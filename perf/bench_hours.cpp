// Hours-scale ST-Isomap: exact, blockwise (HDF5 scratch file) and landmark on N designed
// points, and the incremental update against a full recompute. One method per process, so
// /usr/bin/time's peak RSS is that method's (perf/hours_scale.sh runs them all and compares).
//
//   bench_hours --points N --method exact|blockwise|landmark [--landmarks M] [--landmark-weights voronoi|uniform]
//               [--scratch DIR] [--out Y.bin]
//   bench_hours --points N --append FRACTION [--extra-columns P] [--tolerance-floor T]
//                                                       (incremental vs full, both timed here)
//
// Data: trajectories across a swiss roll (tests/unit/manifold/hours_scale_test.cpp's design),
// sampled about evenly along and across it, mode st (WTN + CTN, k = 8, c_atn < 0).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include "engine/numeric/stopwatch.hpp"
#include "engine/manifold/blockwise_geodesics.hpp"
#include "engine/manifold/incremental.hpp"
#include "engine/manifold/st_isomap.hpp"
#include "perf/swiss_roll_paths.hpp"
#include "engine/manifold/streamed_mds.hpp"
#include "engine/manifold/warm_mds.hpp"
#include "io/archive/geodesic_file.hpp"

namespace {

using namespace mv;

using perf::Roll;
using perf::swiss_roll_paths;

const char* arg(int argc, char** argv, const std::string& name, const char* fallback) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (name == argv[i]) return argv[i + 1];
  }
  return fallback;
}

int run_method(const Roll& roll, const std::string& method, const LandmarkOptions& landmark, const std::string& scratch,
               const std::string& out) {
  StIsomapOptions o = perf::roll_options();
  o.landmark = landmark;
  if (method == "exact")
    o.geodesic_method = GeodesicMethod::exact;
  else if (method == "blockwise")
    o.geodesic_method = GeodesicMethod::blockwise;
  else if (method == "landmark")
    o.geodesic_method = GeodesicMethod::landmark;
  else {
    std::fprintf(stderr, "unknown method %s\n", method.c_str());
    return 1;
  }
  o.geodesic_store = [&](Eigen::Index n) -> std::unique_ptr<GeodesicStore> {
    return std::make_unique<io::Hdf5GeodesicStore>(scratch + "/bench_hours_geodesics.h5", n, 256);
  };
  const auto t0 = std::chrono::steady_clock::now();
  const StIsomapResult r = st_isomap(roll.points, roll.starts, o);
  const double wall = seconds_since(t0);
  if (r.summary.status != StIsomapStatus::ok) {
    std::fprintf(stderr, "%s\n", r.summary.BriefReport().c_str());
    return 2;
  }
  std::printf(
      "method %s N %lld wall_s %.2f graph_s %.2f geodesics_s %.2f eigensolve_s %.2f products %lld\n", method.c_str(),
      static_cast<long long>(roll.points.rows()), wall,
      r.summary.times.neighbors_s + r.summary.times.graph_s + std::max(0.0, r.summary.times.temporal_neighbors_s),
      r.summary.times.geodesics_s, r.summary.times.eigensolve_s,
      static_cast<long long>(r.summary.eigensolver.matrix_vector_products));
  if (!out.empty()) {
    std::ofstream file(out, std::ios::binary);
    const Eigen::MatrixXd y = r.embedding;  // column-major N×d doubles
    file.write(reinterpret_cast<const char*>(y.data()), static_cast<std::streamsize>(sizeof(double) * y.size()));
  }
  return 0;
}

int run_append(const Roll& all, int sequences, int samples, double fraction, const WarmMdsOptions& warm_options) {
  const int new_sequences = std::max(1, static_cast<int>(std::lround(fraction * sequences)));
  const Eigen::Index n_old = static_cast<Eigen::Index>(sequences - new_sequences) * samples;
  Roll old;
  old.points = all.points.topRows(n_old);
  old.starts.assign(all.starts.begin(), all.starts.end() - new_sequences);
  const StIsomapOptions o = perf::roll_options();
  StIsomapResult step1_old, step1_new;
  const NeighborhoodGraph old_graph = st_isomap_graph(old.points, old.starts, o, step1_old);
  // The state an earlier run left: old geodesics and embedding (not timed).
  GeodesicResult old_geo = geodesic_distances(old_graph);
  MemoryGeodesicStore old_store(n_old);
  old_store.write_rows(0, old_geo.distances);
  old_geo.distances = GeodesicMatrix();
  const MdsResult old_mds = streamed_classical_mds(old_store, o.mds_options());

  // Full recompute: graph, all-pairs geodesics, cold Lanczos.
  auto t0 = std::chrono::steady_clock::now();
  const NeighborhoodGraph new_graph = st_isomap_graph(all.points, all.starts, o, step1_new);
  const double graph_s = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  const GeodesicResult full = geodesic_distances(new_graph);
  const double full_geo_s = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  const MdsResult cold = classical_mds(full.distances, o.mds_options());
  const double cold_s = seconds_since(t0);

  // Incremental: the same new graph, the old geodesics updated where they lie (an earlier run's
  // matrix in memory, not timed) and the new rows added, warm block Lanczos.
  AppendedGeodesicStore out(old_store.matrix());
  t0 = std::chrono::steady_clock::now();
  const IncrementalGeodesicResult inc = update_geodesics_in_place(old_graph, new_graph, out);
  const double inc_geo_s = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  const WarmMdsResult warm_block = warm_classical_mds(out, o.mds_options(), old_mds.embedding, warm_options);
  const MdsResult& warm = warm_block.mds;
  const double warm_s = seconds_since(t0);

  GeodesicMatrix updated(all.points.rows(), all.points.rows());
  out.read_block(0, 0, updated);
  const Eigen::ArrayXXf rel = (updated - full.distances).array().abs() / full.distances.array().max(1e-30f);
  const double embed_rel = (warm.embedding - cold.embedding).norm() / cold.embedding.norm();
  std::printf("append N_old %lld N_new %lld (%.1f %%)\n", static_cast<long long>(n_old),
              static_cast<long long>(all.points.rows() - n_old),
              100.0 * (all.points.rows() - n_old) / all.points.rows());
  std::printf("  graph (both) %.2f s\n", graph_s);
  std::printf("  full:        geodesics %.2f s + Lanczos %.2f s (%lld products) = %.2f s\n", full_geo_s, cold_s,
              static_cast<long long>(cold.summary.matrix_vector_products), full_geo_s + cold_s);
  std::printf(
      "  incremental: geodesics %.3f s + warm block Krylov %.3f s (%lld passes, basis of %lld columns%s) = %.3f s  "
      "(%.1f %% of full)\n",
      inc_geo_s, warm_s, static_cast<long long>(warm_block.passes),
      static_cast<long long>(warm.summary.lanczos_vectors), warm_block.fell_back ? ", fell back to cold Lanczos" : "",
      inc_geo_s + warm_s, 100.0 * (inc_geo_s + warm_s) / (full_geo_s + cold_s));
  std::printf("  old sources updated %lld, recomputed %lld; raised edges %lld, lowered %lld; shortened entries %lld\n",
              static_cast<long long>(inc.updated_sources), static_cast<long long>(inc.recomputed_sources),
              static_cast<long long>(inc.raised_edges), static_cast<long long>(inc.lowered_edges),
              static_cast<long long>(inc.shortened_entries));
  std::printf(
      "  incremental geodesics: new rows %.3f s, old rows %.3f s, store reads/writes %.3f s; lost entries %lld\n",
      inc.new_rows_s, inc.old_rows_s, inc.store_s, static_cast<long long>(inc.lost_entries));
  std::printf("  agreement: distances max rel %.2e, embedding rel %.2e\n", static_cast<double>(rel.maxCoeff()),
              embed_rel);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const long points = std::atol(arg(argc, argv, "--points", "8000"));
  const int samples = 100;
  const int sequences = static_cast<int>(std::max(2L, points / samples));
  const Roll roll = swiss_roll_paths(sequences, samples, 1);
  const std::string append = arg(argc, argv, "--append", "");
  if (!append.empty()) {
    WarmMdsOptions warm;
    warm.extra_columns = std::atoi(arg(argc, argv, "--extra-columns", "2"));
    if (const char* floor = arg(argc, argv, "--tolerance-floor", nullptr)) warm.tolerance_floor = std::atof(floor);
    return run_append(roll, sequences, samples, std::atof(append.c_str()), warm);
  }
  LandmarkOptions landmark;
  landmark.landmarks = std::atoi(arg(argc, argv, "--landmarks", "500"));
  const std::string weights = arg(argc, argv, "--landmark-weights", "voronoi");
  if (weights == "uniform")
    landmark.weights = LandmarkWeights::uniform;
  else if (weights != "voronoi") {
    std::fprintf(stderr, "unknown landmark weights %s\n", weights.c_str());
    return 1;
  }
  return run_method(roll, arg(argc, argv, "--method", "exact"), landmark, arg(argc, argv, "--scratch", "/tmp"),
                    arg(argc, argv, "--out", ""));
}
