#pragma once
// The global vocabulary's first pass with `global.incremental`: its geodesics (N×N floats)
// are kept beside the archive between derives, so that the derive after sessions are
// appended updates them (engine/manifold/st_isomap_update.hpp: only the paths the new
// segments change, the eigensolve from the stored embedding) instead of recomputing all
// pairs. The kept file is <dir>/<archive>.global-geodesics.h5 (io/archive/geodesic_file.hpp)
// with the pass's neighbourhood graph (so the update does not search the old neighbours
// again) and a provenance attribute; it is used only when it is provably the prior of this input:
// the same parameters, made by the vocabulary now stored, and the earlier segments (their
// vectors and sequence breaks, by SHA-256) the first rows of the input now. Otherwise, and
// the reason is logged and recorded, the pass runs in full and keeps its own geodesics.
//
// The kept file is replaced only after the archive commit (write a temporary, rename), so a
// killed derive leaves either the old file, which no longer matches the stored vocabulary
// and is ignored, or the new one.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "engine/manifold/geodesic_store.hpp"
#include "engine/manifold/neighborhood_graph.hpp"
#include "engine/manifold/st_isomap.hpp"
#include "io/archive/archive.hpp"

namespace mv::jobs {

class GlobalPrimitivePass {
 public:
  /// `kept_path`: the kept file. `params_hash`: the global stage's parameters. `in_memory_max`:
  /// up to this many segments the new geodesics are held in memory until kept.
  GlobalPrimitivePass(const io::ArchiveReader& archive, std::string kept_path, std::string params_hash,
                      Eigen::Index in_memory_max);
  ~GlobalPrimitivePass();
  GlobalPrimitivePass(const GlobalPrimitivePass&) = delete;
  GlobalPrimitivePass& operator=(const GlobalPrimitivePass&) = delete;

  /// VocabularyOptions::primitive_pass.
  StIsomapResult operator()(PointMatrix points, const std::vector<Eigen::Index>& starts,
                            const StIsomapOptions& options);

  /// After the archive commit: the geodesics of the last call become the kept file, stamped
  /// with the vocabulary's input hash. Throws ArchiveError when the file cannot be written.
  void keep(const std::string& vocabulary_input_hash);

  /// How the last call ran: "incremental: ..." or "full: <why no prior was used>".
  const std::string& update() const { return update_; }
  Eigen::Index prior_points() const { return prior_points_; }

 private:
  std::string find_prior(const PointMatrix& points, const std::vector<Eigen::Index>& starts,
                         const StIsomapOptions& options, Eigen::Index& prior_points);

  const io::ArchiveReader& archive_;
  std::string kept_path_;
  std::string params_hash_;
  Eigen::Index in_memory_max_;
  std::unique_ptr<GeodesicStore> geodesics_;
  NeighborhoodGraph graph_;  // of geodesics_, kept with them
  std::string provenance_;   // of geodesics_, without the vocabulary's input hash
  std::string update_ = "not run";
  Eigen::Index prior_points_ = 0;
};

/// SHA-256 of the first `rows` points (bytes of each row's doubles) and the sequence starts
/// below `rows`: what an update checks its prior's input against.
std::string prefix_sha256(const PointMatrix& points, const std::vector<Eigen::Index>& starts, Eigen::Index rows);

}  // namespace mv::jobs
