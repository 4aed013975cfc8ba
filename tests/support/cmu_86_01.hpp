#pragma once
// CMU 86_01 from data/sample for the vocab tests: the take at 120 Hz / step (every step-th
// frame, as a capture at that rate would sample it) and its action labels, read through
// io::read_labels_csv, in frames of that rate.

#include <algorithm>
#include <string>
#include <vector>

#include "engine/eval/frame_labels.hpp"
#include "io/labels/labels_csv.hpp"
#include "io/motion/motion_file.hpp"

namespace mv::test {

inline Motion take_86_01(int step = 1) {
  Motion m = io::read_motion_file(std::string(MV_SAMPLE_DATA_DIR) + "/86_01.amc");
  if (step == 1) return m;
  const Eigen::Index frames = (m.frames.rows() + step - 1) / step;
  for (Eigen::Index i = 0; i < frames; ++i) m.frames.row(i) = m.frames.row(i * step);
  m.frames.conservativeResize(frames, Eigen::NoChange);
  m.frame_time_s *= step;
  return m;
}

/// The labelled actions (ids in order of first appearance), frames divided by `step`.
inline std::vector<LabelledRange> actions_86_01(int step = 1) {
  const io::LabelsFile file = io::read_labels_csv(std::string(MV_SAMPLE_DATA_DIR) + "/86_01.labels.csv");
  std::vector<std::string> names;
  std::vector<LabelledRange> out;
  for (const io::LabelRow& row : file.rows) {
    auto it = std::find(names.begin(), names.end(), row.label);
    if (it == names.end()) it = names.insert(names.end(), row.label);
    out.push_back({row.start_frame / step, row.end_frame / step, static_cast<int>(it - names.begin())});
  }
  return out;
}

}  // namespace mv::test
