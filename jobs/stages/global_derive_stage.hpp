#pragma once
// The global vocabulary: one derivation over the segments of every session of an archive
// (sessions in archive order, streams in order; a sequence break between any two streams,
// so between sessions too), written under /vocab/_global/ with a map from each session's
// primitives to the global ones. The ST-Isomap method (exact, blockwise, landmark) follows
// the config's `global:` section, chosen by size when auto, and is recorded in the output.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/config/config.hpp"
#include "jobs/stages/derive_stage.hpp"

namespace mv::jobs {

inline constexpr const char* kGlobalVocabulary = "_global";

struct GlobalDeriveInput {
  DeriveInput input;
  /// Sessions that contributed, in order, and the first segment of each (plus the end).
  std::vector<std::string> sessions;
  std::vector<Eigen::Index> session_first;
  /// Sessions left out (no segments, other DOFs), "session: reason".
  std::vector<std::string> skipped;
  /// Stream index within its session of each segment (input.origin.stream_of is global).
  std::vector<int> session_stream_of;
};

/// Every segmented session's segments, concatenated.
GlobalDeriveInput global_derive_input(const io::ArchiveReader& archive);

/// For session primitive p: the global primitive most of its segments belong to (first on
/// ties) and that share of its segments.
struct PrimitiveMap {
  std::vector<int> global_of;
  std::vector<double> share;
};
PrimitiveMap map_primitives(const std::vector<int>& session_primitive_of, const std::vector<int>& global_primitive_of,
                            int session_primitives);

/// Derives and writes /vocab/_global (one commit), skipped when its stamp is current unless
/// `force`. `scratch_dir`: where the blockwise geodesics file goes ("" = beside the archive).
StageSummary run_global_derive_stage(io::ArchiveWriter& archive, const io::Config& config, bool force);

}  // namespace mv::jobs
