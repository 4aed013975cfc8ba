#pragma once
// Names inside the archive file (ARCHITECTURE.md, "The archive (HDF5)"). Every stage
// builds its paths here, so the layout is written down once.

#include <array>
#include <string>
#include <string_view>

namespace mv::io::layout {

/// Root attribute `format`, and the version this code writes and reads. Version 2 stores
/// every string fixed-length (internal/fixed_strings.hpp); version 1 (variable-length) is
/// refused with a request to re-ingest.
inline constexpr std::string_view kFormatName = "motionvocab-archive";
inline constexpr long kFormatVersion = 2;

inline constexpr std::string_view kSessionsGroup = "/sessions";
inline constexpr std::string_view kVocabGroup = "/vocab";
inline constexpr std::string_view kRunsGroup = "/runs";

inline std::string session_path(std::string_view session) {
  return std::string(kSessionsGroup) + "/" + std::string(session);
}
inline std::string streams_path(std::string_view session) { return session_path(session) + "/streams"; }
inline std::string stream_path(std::string_view session, std::string_view stream) {
  return streams_path(session) + "/" + std::string(stream);
}
/// /vocab/<session>/ (io/archive/vocabulary_store.cpp writes it), N segments, P primitives,
/// S samples per primitive, d1/d2 embedding dimensions:
///   attrs: params, params_hash, input_hash, normalized_frames, primitive_count,
///          behavior_count, samples_per_primitive, summary (JSON)
///   segment_stream      int32   [N]        stream (by order) of each segment
///   segment_range       int64   [N, 2]     half-open frames in that stream
///   embedding1          float64 [N, d1]    primitive_of int32 [N]
///   embedding2          float64 [N, d2]    behavior_of  int32 [N]
///   sample_coordinates  float64 [P, S, d1] where each sample was taken in embedding1
///   sample_weights      float64 [N, S]     Shepard weight of segment i in sample s of
///                                          primitive_of[i] (a sample's weights sum to 1)
///   sample_durations    float64 [P, S]     seconds
///   behaviors/<b>/components int32, transition_counts int32 [P, P],
///   transitions float64 [P, P], valid uint8 [P, P], dof_names, eigenvalues1/2,
///   residual_variance1/2
/// Sampled trajectories are not stored (they would be S × the session's segment data):
/// sample s of primitive p is Σ_{i : primitive_of[i] = p} sample_weights[i, s] ·
/// normalized[i], with `normalized` the streams' [segment, frame, dof] datasets
/// concatenated in segment_stream order (what vocabulary_store's reader does).
inline std::string vocab_path(std::string_view session) {
  return std::string(kVocabGroup) + "/" + std::string(session);
}

inline std::string run_path(std::string_view run_id) { return std::string(kRunsGroup) + "/" + std::string(run_id); }

/// Datasets a later stage writes into a stream group, by the stage's name.
struct StageObject {
  std::string_view stage;
  std::string_view object;
};
inline constexpr std::array<StageObject, 2> kStreamStageObjects = {{
    {"segmented", "segments"},
    {"normalized", "normalized"},
}};
/// Objects under /vocab/<session>/ that show how far derivation has come.
inline constexpr std::array<StageObject, 5> kVocabStageObjects = {{
    {"embedding1", "embedding1"},
    {"primitives", "primitive_of"},
    {"embedding2", "embedding2"},
    {"behaviors", "behavior_of"},
    {"transitions", "transitions"},
}};

}  // namespace mv::io::layout
