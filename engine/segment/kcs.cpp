#include "engine/segment/kcs.hpp"

#include <tbb/blocked_range.h>
#include "engine/parallel/parallel_for.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "engine/skeleton/forward_kinematics.hpp"
#include "engine/skeleton/kinematic_chain.hpp"

namespace mv {

std::string to_string(ThresholdUnit unit) {
  return unit == ThresholdUnit::kBodyHeight ? "body_height" : "skeleton_units";
}

std::optional<ThresholdUnit> threshold_unit_from_string(std::string_view text) {
  if (text == "body_height") return ThresholdUnit::kBodyHeight;
  if (text == "skeleton_units") return ThresholdUnit::kSkeletonUnits;
  return std::nullopt;
}

std::string KcsOptions::Validate() const {
  std::ostringstream why;
  if (!(threshold > 0))
    why << "threshold = " << threshold << "; violated: threshold > 0";
  else if (!(window_s >= 0))
    why << "window_s = " << window_s << "; violated: window_s >= 0";
  else if (!(merge_gap_s >= 0))
    why << "merge_gap_s = " << merge_gap_s << "; violated: merge_gap_s >= 0";
  else if (!(min_segment_s >= 0))
    why << "min_segment_s = " << min_segment_s << "; violated: min_segment_s >= 0";
  else if (!(tie_tolerance >= 0 && tie_tolerance < 1))
    why << "tie_tolerance = " << tie_tolerance << "; violated: 0 <= tie_tolerance < 1";
  return why.str();
}

double body_height(const Skeleton& skeleton) {
  const std::vector<float> rest(skeleton.channel_count(), 0.0f);
  Pose pose;
  forward_kinematics(skeleton, rest, pose);
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    for (const Eigen::Vector3d& p : {pose.position[j], pose.end_site[j]}) {
      low = std::min(low, p.y());
      high = std::max(high, p.y());
    }
  }
  return high - low;
}

namespace {

std::vector<int> first_children(const Skeleton& skeleton) {
  std::vector<int> child(skeleton.joint_count(), -1);
  for (int j = skeleton.joint_count() - 1; j > 0; --j) child[skeleton.joints[j].parent] = j;
  return child;
}

// The point of joint j a centroid averages: the joint, or with kBoneEnd the far end of its
// bone (its first child, else its End Site).
struct CentroidPointRef {
  int joint = 0;
  bool end_site = false;
};

}  // namespace

std::vector<Eigen::MatrixX3d> substructure_centroids(const Motion& motion, const ResolvedProfile& profile,
                                                     int first_frame) {
  const int n = motion.frame_count() - first_frame;
  if (first_frame < 0 || n < 0) throw std::invalid_argument("substructure_centroids: first_frame out of range");
  const std::size_t n_sub = profile.substructures.size();
  // Built one by one (not copied from a prototype): the parallel loop below is their
  // first touch.
  std::vector<Eigen::MatrixX3d> centroids;
  centroids.reserve(n_sub);
  for (std::size_t s = 0; s < n_sub; ++s) centroids.emplace_back(n, 3);
  const std::vector<int> child = first_children(motion.skeleton);
  std::vector<std::vector<CentroidPointRef>> points(n_sub);
  std::vector<int> targets;
  for (std::size_t s = 0; s < n_sub; ++s) {
    for (int j : profile.substructures[s].joints) {
      CentroidPointRef point{j, false};
      if (profile.centroid_point == CentroidPoint::kBoneEnd)
        point = child[j] >= 0 ? CentroidPointRef{child[j], false} : CentroidPointRef{j, true};
      points[s].push_back(point);
      targets.push_back(point.joint);
    }
  }
  if (motion.frames.cols() != motion.skeleton.channel_count()) {
    throw std::invalid_argument("substructure_centroids: frames have " + std::to_string(motion.frames.cols()) +
                                " columns, the skeleton " + std::to_string(motion.skeleton.channel_count()) +
                                " channels");
  }
  std::vector<int> end_site_targets;
  for (const std::vector<CentroidPointRef>& list : points) {
    for (const CentroidPointRef& point : list) {
      if (point.end_site) end_site_targets.push_back(point.joint);
    }
  }
  // Only the joints the centroids need, and their ancestors, are posed, by a chain compiled
  // once (kinematic_chain.hpp); the root's own transform is the identity, which puts every
  // position in the root frame directly.
  const KinematicChain prototype(motion.skeleton, targets, end_site_targets, /*in_root_frame=*/true);
  mv::parallel_for(tbb::blocked_range<int>(0, n, 512), [&](const tbb::blocked_range<int>& range) {
    KinematicChain chain = prototype;
    for (int f = range.begin(); f != range.end(); ++f) {
      chain.pose(motion.frames.row(first_frame + f).data());
      for (std::size_t s = 0; s < n_sub; ++s) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const CentroidPointRef& point : points[s]) {
          sum += point.end_site ? chain.end_site(point.joint) : chain.position(point.joint);
        }
        centroids[s].row(f) = (sum / static_cast<double>(points[s].size())).transpose();
      }
    }
  });
  return centroids;
}

std::vector<int> kcs_boundaries(const Eigen::MatrixX3d& centroid, double threshold, int window, double tolerance) {
  const int n = static_cast<int>(centroid.rows());
  std::vector<int> boundaries;
  std::vector<double> distance(n, 0.0);
  int b = 0;
  while (b < n - 1) {
    // Distances from c(b) are computed lazily, only as far as the window needs them,
    // so one pass over the stream costs O(T * window) however many boundaries it has.
    int computed = b;
    auto distance_up_to = [&](int last) {
      for (; computed < last; ++computed)
        distance[computed + 1] = (centroid.row(computed + 1) - centroid.row(b)).norm();
    };
    int next = -1;
    for (int t = b + 1; t < n && next < 0; ++t) {
      distance_up_to(t);
      if (!(distance[t] > threshold)) continue;
      const int lo = std::max(b + 1, t - window);
      const int hi = std::min(n - 1, t + window);
      distance_up_to(hi);
      if (tolerance > 0) {
        // Near-ties: no skipping ahead, as a later frame may be within tolerance too.
        if (distance[t] + tolerance >= *std::max_element(distance.begin() + lo, distance.begin() + hi + 1)) next = t;
        continue;
      }
      const double before_max = *std::max_element(distance.begin() + lo, distance.begin() + t + 1);
      const auto after = std::max_element(distance.begin() + t + 1, distance.begin() + hi + 1);
      if (after == distance.begin() + hi + 1 || distance[t] >= *after) {
        if (distance[t] >= before_max) next = t;
        continue;
      }
      // The first maximum u of (t, hi] beats t, and every t' in (t, u) too: d(t') < d(u)
      // and u lies in the window of t'. Resume at u (same boundaries, fewer windows).
      t = static_cast<int>(after - distance.begin()) - 1;
    }
    if (next < 0) break;
    boundaries.push_back(next);
    b = next;
  }
  return boundaries;
}

std::vector<MergedBoundary> merge_boundaries(const std::vector<std::vector<int>>& per_substructure, int gap, int end) {
  std::vector<std::pair<int, int>> all;  // (frame, substructure)
  for (std::size_t s = 0; s < per_substructure.size(); ++s) {
    for (int frame : per_substructure[s]) all.emplace_back(frame, static_cast<int>(s));
  }
  std::sort(all.begin(), all.end());
  std::vector<MergedBoundary> merged;
  std::size_t i = 0;
  while (i < all.size()) {
    const int group_first = all[i].first;
    long long sum = 0;
    int count = 0;
    int sources = 0;
    while (i < all.size() && all[i].first - group_first <= gap) {
      sum += all[i].first;
      ++count;
      sources |= 1 << all[i].second;
      ++i;
    }
    const int frame = static_cast<int>(std::lround(static_cast<double>(sum) / count));
    if ((!merged.empty() && frame - merged.back().frame <= gap) || end - frame <= gap) continue;
    merged.push_back({frame, sources});
  }
  return merged;
}

}  // namespace mv
