#pragma once
// Labelled frame ranges from CSV: the manual segmenter's boundaries and the ground truth
// of evaluation. Header `session,start_frame,end_frame` then either `label` (one action
// per range, as in 86_01.labels.csv) or `primitive,behavior` (the generator's truth), or
// nothing. Frames are 0-based, half-open. `session` names a stream: its session id, or
// `session/stream` when the session has several streams.

#include <cstdint>
#include <string>
#include <vector>

namespace mv::io {

struct LabelRow {
  std::string stream_key;
  std::int64_t start_frame = 0;
  std::int64_t end_frame = 0;
  /// `label`, or `primitive` for the generator's columns; empty when absent.
  std::string label;
  /// `behavior` (generator files only).
  std::string behavior;
};

struct LabelsFile {
  std::vector<LabelRow> rows;
  bool has_label = false;
  bool has_primitive_behavior = false;
};

/// Parses CSV text; throws ParseError with file:line on a bad header or row
/// (wrong column count, non-integer or reversed frames).
LabelsFile parse_labels_csv(const std::string& text, const std::string& source);
LabelsFile read_labels_csv(const std::string& path);

/// Rows for one stream: those whose key is `session/stream`, or `session` when the
/// session has a single stream. In file order.
std::vector<LabelRow> rows_for_stream(const LabelsFile& file, const std::string& session, const std::string& stream,
                                      bool single_stream_session);

}  // namespace mv::io
