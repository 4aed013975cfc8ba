#pragma once
// Tenenbaum's residual variance (Tenenbaum, de Silva & Langford 2000, Fig. 2): how much of
// the input distances an embedding fails to explain, 1 − r²(D_X, D_Y), r the linear
// correlation over all pairs i < j between the input-space distances D_X (geodesic for
// Isomap, Euclidean for PCA) and the Euclidean distances D_Y in the embedding, reported for
// the first 1, 2, …, d embedding dimensions. Sums run in a fixed order (rows in parallel,
// combined sequentially): identical for any thread count.

#include <Eigen/Core>

#include "engine/manifold/matrix_types.hpp"

namespace mv {

/// Residual variance per dimension against a symmetric distance matrix (N×N).
Eigen::VectorXd residual_variance(const Eigen::Ref<const GeodesicMatrix>& distances,
                                  const Eigen::Ref<const Eigen::MatrixXd>& embedding);

/// Residual variance per dimension against the Euclidean distances between the rows of
/// `points` (computed exactly in double, block by block; O(N²·D)).
Eigen::VectorXd residual_variance_euclidean(const Eigen::Ref<const PointMatrix>& points,
                                            const Eigen::Ref<const Eigen::MatrixXd>& embedding);

}  // namespace mv
