#include "engine/eval/frame_labels.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace mv {

namespace {

void check_range(std::int64_t start, std::int64_t end, std::size_t index, const char* what) {
  if (start < 0 || end <= start) {
    throw std::invalid_argument(std::string(what) + " " + std::to_string(index) + ": expected 0 <= start < end, got [" +
                                std::to_string(start) + ", " + std::to_string(end) + ")");
  }
}

}  // namespace

std::vector<int> frame_labels(std::span<const LabelledRange> ranges, std::int64_t frame_count, int unlabelled) {
  if (frame_count < 0) {
    throw std::invalid_argument("frame_labels: expected frame_count >= 0, got " + std::to_string(frame_count));
  }
  std::vector<int> labels(static_cast<std::size_t>(frame_count), unlabelled);
  std::vector<bool> assigned(static_cast<std::size_t>(frame_count), false);
  for (std::size_t r = 0; r < ranges.size(); ++r) {
    const LabelledRange& range = ranges[r];
    check_range(range.start, range.end, r, "frame_labels: range");
    if (range.end > frame_count) {
      throw std::invalid_argument("frame_labels: range " + std::to_string(r) + " ends at " + std::to_string(range.end) +
                                  ", expected <= frame_count " + std::to_string(frame_count));
    }
    for (std::int64_t f = range.start; f < range.end; ++f) {
      if (!assigned[f]) {
        assigned[f] = true;
        labels[f] = range.label;
      }
    }
  }
  return labels;
}

std::vector<int> majority_labels(std::span<const FrameRange> segments, std::span<const LabelledRange> labels,
                                 int unlabelled) {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    check_range(labels[i].start, labels[i].end, i, "majority_labels: label range");
  }
  // Label ranges by start; reach[k] = furthest end among the first k+1, which is monotone,
  // so the first range that can reach into a segment is found by binary search.
  std::vector<std::size_t> order(labels.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return labels[a].start < labels[b].start; });
  std::vector<std::int64_t> reach(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    reach[k] = std::max(k ? reach[k - 1] : labels[order[k]].end, labels[order[k]].end);
  }

  struct Coverage {
    int label;
    std::int64_t frames;
    std::int64_t first_frame;
  };
  std::vector<int> result(segments.size(), unlabelled);
  std::vector<Coverage> coverage;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const FrameRange& segment = segments[s];
    check_range(segment.start, segment.end, s, "majority_labels: segment");
    coverage.clear();
    const auto first =
        static_cast<std::size_t>(std::upper_bound(reach.begin(), reach.end(), segment.start) - reach.begin());
    for (std::size_t k = first; k < order.size() && labels[order[k]].start < segment.end; ++k) {
      const LabelledRange& label = labels[order[k]];
      const std::int64_t begin = std::max(label.start, segment.start);
      const std::int64_t overlap = std::min(label.end, segment.end) - begin;
      if (overlap <= 0) continue;
      auto it =
          std::find_if(coverage.begin(), coverage.end(), [&](const Coverage& c) { return c.label == label.label; });
      if (it == coverage.end()) {
        coverage.push_back({label.label, overlap, begin});
      } else {
        it->frames += overlap;
        it->first_frame = std::min(it->first_frame, begin);
      }
    }
    const Coverage* best = nullptr;
    for (const Coverage& c : coverage) {
      if (!best || c.frames > best->frames || (c.frames == best->frames && c.first_frame < best->first_frame)) {
        best = &c;
      }
    }
    if (best) result[s] = best->label;
  }
  return result;
}

LabelledPairs labelled_pairs(std::span<const int> reference, std::span<const int> clusters, int unlabelled) {
  if (reference.size() != clusters.size()) {
    throw std::invalid_argument("labelled_pairs: expected equal sizes, got " + std::to_string(reference.size()) +
                                " reference and " + std::to_string(clusters.size()) + " cluster labels");
  }
  LabelledPairs pairs;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    if (reference[i] != unlabelled && clusters[i] != unlabelled) {
      pairs.reference.push_back(reference[i]);
      pairs.clusters.push_back(clusters[i]);
    }
  }
  return pairs;
}

}  // namespace mv
