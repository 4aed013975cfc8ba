#include "engine/eval/boundary_metrics.hpp"

#include <algorithm>
#include <stdexcept>
#include <tuple>

namespace mv {

namespace {

void check_boundaries(std::span<const std::int64_t> boundaries, std::int64_t frame_count, const char* what) {
  for (std::size_t i = 0; i < boundaries.size(); ++i) {
    if (boundaries[i] < 0 || boundaries[i] > frame_count) {
      throw std::invalid_argument(std::string("compare_boundaries: ") + what + " boundary " + std::to_string(i) +
                                  " = " + std::to_string(boundaries[i]) + ", expected within [0, " +
                                  std::to_string(frame_count) + "]");
    }
    if (i > 0 && boundaries[i] <= boundaries[i - 1]) {
      throw std::invalid_argument(std::string("compare_boundaries: ") + what +
                                  " boundaries must be strictly increasing, got " + std::to_string(boundaries[i - 1]) +
                                  " then " + std::to_string(boundaries[i]) + " at index " + std::to_string(i));
    }
  }
}

double ratio(std::int64_t numerator, std::int64_t denominator) {
  return denominator == 0 ? 1.0 : static_cast<double>(numerator) / static_cast<double>(denominator);
}

void fill_ratios(BoundaryAgreement& a) {
  a.precision = ratio(a.matched_count, a.detected_count);
  a.recall = ratio(a.reference_hits, a.reference_count);
  a.matched_recall = ratio(a.matched_count, a.reference_count);
  a.f1 = ratio(2 * a.matched_count, a.detected_count + a.reference_count);
  a.chance_recall =
      a.frame_count == 0 ? 0.0 : static_cast<double>(a.covered_frames) / static_cast<double>(a.frame_count);
}

}  // namespace

std::string BoundaryMatchOptions::Validate() const {
  if (tolerance_frames < 0) {
    return "tolerance_frames = " + std::to_string(tolerance_frames) + "; violated: tolerance_frames >= 0";
  }
  return {};
}

BoundaryAgreement compare_boundaries(std::span<const std::int64_t> detected, std::span<const std::int64_t> reference,
                                     std::int64_t frame_count, const BoundaryMatchOptions& options) {
  if (const std::string why = options.Validate(); !why.empty()) {
    throw std::invalid_argument("BoundaryMatchOptions: " + why);
  }
  if (frame_count <= 0) {
    throw std::invalid_argument("compare_boundaries: expected frame_count > 0, got " + std::to_string(frame_count));
  }
  check_boundaries(detected, frame_count, "detected");
  check_boundaries(reference, frame_count, "reference");
  const std::int64_t tolerance = options.tolerance_frames;

  BoundaryAgreement result;
  result.detected_count = static_cast<std::int64_t>(detected.size());
  result.reference_count = static_cast<std::int64_t>(reference.size());
  result.frame_count = frame_count;

  // Candidate pairs within the tolerance; for each reference they are a contiguous run of
  // the sorted detections.
  std::vector<std::tuple<std::int64_t, std::size_t, std::size_t>> pairs;
  for (std::size_t r = 0; r < reference.size(); ++r) {
    auto d = static_cast<std::size_t>(std::lower_bound(detected.begin(), detected.end(), reference[r] - tolerance) -
                                      detected.begin());
    if (d < detected.size() && detected[d] <= reference[r] + tolerance) ++result.reference_hits;
    for (; d < detected.size() && detected[d] <= reference[r] + tolerance; ++d) {
      const std::int64_t distance =
          detected[d] > reference[r] ? detected[d] - reference[r] : reference[r] - detected[d];
      pairs.emplace_back(distance, r, d);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> reference_taken(reference.size(), false);
  std::vector<bool> detected_taken(detected.size(), false);
  for (const auto& [distance, r, d] : pairs) {
    if (reference_taken[r] || detected_taken[d]) continue;
    reference_taken[r] = detected_taken[d] = true;
    ++result.matched_count;
  }

  // Frames 0 .. frame_count-1 within the tolerance of a detection: a union of intervals,
  // already in order because the detections are.
  std::int64_t covered_until = 0;  // frames below this are counted
  for (const std::int64_t d : detected) {
    const std::int64_t first = std::max(covered_until, d - tolerance);
    const std::int64_t last = std::min(frame_count - 1, d + tolerance);
    if (last >= first) {
      result.covered_frames += last - first + 1;
      covered_until = last + 1;
    }
  }
  fill_ratios(result);
  return result;
}

BoundaryAgreement pool_boundary_agreements(std::span<const BoundaryAgreement> parts) {
  BoundaryAgreement pooled;
  for (const BoundaryAgreement& part : parts) {
    pooled.detected_count += part.detected_count;
    pooled.reference_count += part.reference_count;
    pooled.matched_count += part.matched_count;
    pooled.reference_hits += part.reference_hits;
    pooled.covered_frames += part.covered_frames;
    pooled.frame_count += part.frame_count;
  }
  fill_ratios(pooled);
  return pooled;
}

}  // namespace mv
