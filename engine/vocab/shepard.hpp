#pragma once
// Shepard's interpolation (paper §4.2): a primitive motion module maps a point of its
// region of the embedding to a joint-angle trajectory as the inverse-distance-weighted
// mean of its exemplars' trajectories. Exact at exemplars; with positive weights that
// sum to one every result lies inside the exemplars' per-DOF range.

#include <Eigen/Core>
#include <string>

namespace mv {

struct ShepardOptions {
  /// Power p of the inverse-distance weights 1 / d^p (Shepard's original p = 2). Larger
  /// values make each exemplar dominate a larger neighbourhood around itself.
  double power = 2.0;
  std::string Validate() const;
};

class ShepardInterpolator {
 public:
  /// `coordinates`: exemplars' embedding coordinates (m × d). `values`: their trajectories,
  /// one row per exemplar (m × V). Both are referenced, not copied: they must outlive this.
  ShepardInterpolator(const Eigen::MatrixXd& coordinates, const Eigen::MatrixXf& values,
                      const ShepardOptions& options = {});

  /// Inverse-distance weights of the exemplars at `point` (size m, sum 1). At an exemplar
  /// (distance 0) that exemplar gets weight 1 and the others 0.
  Eigen::VectorXd weights(const Eigen::VectorXd& point) const;

  /// The interpolated trajectory at `point` (size V).
  Eigen::VectorXf interpolate(const Eigen::VectorXd& point) const { return combine(weights(point)); }

  /// The exemplars' trajectories mixed with `weights` (size m), accumulated in double.
  Eigen::VectorXf combine(const Eigen::VectorXd& weights) const;

  int exemplar_count() const { return static_cast<int>(coordinates_.rows()); }

 private:
  const Eigen::MatrixXd& coordinates_;
  const Eigen::MatrixXf& values_;
  ShepardOptions options_;
};

}  // namespace mv
