#pragma once
// Names inside the archive file (ARCHITECTURE.md, "The archive (HDF5)"). Every stage
// builds its paths here, so the layout is written down once.

#include <array>
#include <string>
#include <string_view>

namespace mv::io::layout {

/// Root attribute `format`, and the version this code writes and reads.
inline constexpr std::string_view kFormatName = "motionvocab-archive";
inline constexpr long kFormatVersion = 1;

inline constexpr std::string_view kSessionsGroup = "/sessions";
inline constexpr std::string_view kVocabGroup = "/vocab";
inline constexpr std::string_view kRunsGroup = "/runs";

inline std::string session_path(std::string_view session) {
  return std::string(kSessionsGroup) + "/" + std::string(session);
}
inline std::string streams_path(std::string_view session) {
  return session_path(session) + "/streams";
}
inline std::string stream_path(std::string_view session, std::string_view stream) {
  return streams_path(session) + "/" + std::string(stream);
}
inline std::string vocab_path(std::string_view session) {
  return std::string(kVocabGroup) + "/" + std::string(session);
}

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
