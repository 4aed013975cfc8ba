// Landmark MDS variants against the exact embedding, on bench_hours's designed data (mode st
// unless --mode spatial), all from the same m × N landmark distances. The study behind
// landmark_isomap's Voronoi weights (issue #9); it computes the exact N × N geodesics, so keep
// N ≲ 20 000. Per landmark set (max–min from the engine; uniformly random and index-stratified
// random, seeds 1..S): de Silva & Tenenbaum's LMDS; LMDS weighted by the Voronoi cells (what
// landmark_isomap now does); with --quick 0 also the Nyström eigendecomposition of the
// landmark kernel (PCA of the rank-r LMDS embedding) and pivot MDS (Brandes & Pich: top left
// singular vectors of the N × m double-centred squared distances, two eigenvalue scalings).
// Printed: Procrustes residual (% of the extent, translation + rotation/reflection), the same
// with a free linear map ("affine"), and the norm ratio to the exact embedding.
//
//   bench_landmark_variants [--points 8000] [--landmarks 500] [--seeds 6] [--quick 0|1]
//       [--mode st|spatial] [--samples 100 --seed 1 --height H]   (the unit test's roll: 90, 9, 19)
#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>

#include "engine/manifold/geodesics.hpp"
#include "engine/manifold/landmark_isomap.hpp"
#include "engine/manifold/st_isomap.hpp"
#include "perf/swiss_roll_paths.hpp"

namespace {
using namespace mv;
using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;

using perf::Roll;
using perf::swiss_roll_paths;
const char* arg(int argc, char** argv, const std::string& name, const char* fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (name == argv[i]) return argv[i + 1];
  return fallback;
}
double procrustes(const Mat& a, const Mat& b) {
  const Mat ac = a.rowwise() - a.colwise().mean();
  const Mat bc = b.rowwise() - b.colwise().mean();
  const Eigen::JacobiSVD<Mat> svd(ac.transpose() * bc, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Mat al = ac * (svd.matrixU() * svd.matrixV().transpose());
  const double ext = (bc.colwise().maxCoeff() - bc.colwise().minCoeff()).maxCoeff();
  return 100.0 * std::sqrt((al - bc).squaredNorm() / static_cast<double>(b.rows())) / ext;
}
// Procrustes allowing a per-axis-free linear map (affine fit): shows whether only scaling is off.
double affine(const Mat& a, const Mat& b) {
  const Mat ac = a.rowwise() - a.colwise().mean();
  const Mat bc = b.rowwise() - b.colwise().mean();
  const Mat t = ac.colPivHouseholderQr().solve(bc);
  const double ext = (bc.colwise().maxCoeff() - bc.colwise().minCoeff()).maxCoeff();
  return 100.0 * std::sqrt((ac * t - bc).squaredNorm() / static_cast<double>(b.rows())) / ext;
}
double secs(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Top-d PCA of the rows of X (N × r), centred over all rows.
Mat pca(const Mat& x, int d) {
  const Mat xc = x.rowwise() - x.colwise().mean();
  const Eigen::SelfAdjointEigenSolver<Mat> e(xc.transpose() * xc);
  const Eigen::Index r = x.cols();
  Mat y(x.rows(), d);
  for (int c = 0; c < d; ++c) y.col(c) = xc * e.eigenvectors().col(r - 1 - c);
  return y;
}

struct Variants {
  const Mat& exact;
  int d;
  bool quick = false;
  void report(const char* name, const Mat& y, double t) const {
    std::printf("%-48s procrustes %6.3f %%  affine %6.3f %%  norm ratio %.4f  (%.3f s)\n", name, procrustes(y, exact),
                affine(y, exact), (y.rowwise() - y.colwise().mean()).norm() / exact.norm(), t);
  }
  // dl: m × N distances from landmarks L.
  void run(const std::vector<Eigen::Index>& L, const Mat& dl, const char* tag) const {
    const Eigen::Index m = dl.rows(), n = dl.cols();
    Mat sq = dl.array().square();  // m × N
    Mat delta(m, m);
    for (Eigen::Index i = 0; i < m; ++i)
      for (Eigen::Index j = 0; j < m; ++j) delta(i, j) = std::pow(std::min(dl(i, L[j]), dl(j, L[i])), 2);
    const Vec mean_delta = delta.rowwise().mean();
    Mat b = delta;
    b.rowwise() -= delta.colwise().mean();
    b.colwise() -= mean_delta;
    b.array() += delta.mean();
    b *= -0.5;
    const Eigen::SelfAdjointEigenSolver<Mat> eig(b);
    if (!quick) std::printf("[%s] landmark eigenvalues top:", tag);
    if (!quick)
      for (int c = 0; c < 5; ++c) std::printf(" %.4g", eig.eigenvalues()[m - 1 - c]);
    if (!quick) std::printf("  bottom: %.4g %.4g\n", eig.eigenvalues()[0], eig.eigenvalues()[1]);
    // Landmark-centred kernel columns: K (N × m) = −½ (sq_aj − δ̄_j) centred by rows over landmarks.
    // LMDS: y_a = Λ^{-½} Vᵀ k_a, k_a = −½(δ_a − δ̄).
    Mat k = -0.5 * (sq.transpose().rowwise() - mean_delta.transpose());  // N × m
    {
      auto t0 = std::chrono::steady_clock::now();
      Mat y(n, d);
      for (int c = 0; c < d; ++c)
        y.col(c) = k * eig.eigenvectors().col(m - 1 - c) / std::sqrt(eig.eigenvalues()[m - 1 - c]);
      report((std::string(tag) + " LMDS (current)").c_str(), y, secs(t0));
    }
    // Nyström eigendecomposition (positive part, rank r) = PCA of the r-dim LMDS embedding.
    {
      // Weighted LMDS: each landmark weighted by its geodesic Voronoi cell's share of the N points.
      auto t0 = std::chrono::steady_clock::now();
      Vec w = Vec::Zero(m);
      for (Eigen::Index a = 0; a < n; ++a) {
        Eigen::Index best = 0;
        dl.col(a).minCoeff(&best);
        w[best] += 1.0;
      }
      w /= static_cast<double>(n);
      const Vec dbar = delta * w;  // δ̄_l = Σ_k w_k δ_lk
      const double gw = w.dot(dbar);
      Mat bw(m, m);
      for (Eigen::Index i = 0; i < m; ++i)
        for (Eigen::Index j = 0; j < m; ++j) bw(i, j) = -0.5 * (delta(i, j) - dbar[i] - dbar[j] + gw);
      const Vec sw = w.cwiseSqrt();
      const Mat a = sw.asDiagonal() * bw * sw.asDiagonal();
      const Eigen::SelfAdjointEigenSolver<Mat> e(a);
      Mat y(n, d);
      for (int c = 0; c < d; ++c) {
        const Vec u = e.eigenvectors().col(m - 1 - c).cwiseProduct(sw) / std::sqrt(e.eigenvalues()[m - 1 - c]);
        // y_a = ½ λ^{-½} uᵀ D^{½} (δ̄ − δ_a)
        y.col(c) = 0.5 * (dbar.dot(u) - (sq.transpose() * u).array()).matrix();
      }
      if (!quick)
        std::printf("  weighted eigenvalues: %.4g %.4g %.4g\n", e.eigenvalues()[m - 1], e.eigenvalues()[m - 2],
                    e.eigenvalues()[m - 3]);
      report((std::string(tag) + " weighted LMDS (Voronoi)").c_str(), y, secs(t0));
    }
    if (quick) return;
    for (int r : {3, 5, 10, 20, 50, 100, 1000000}) {
      auto t0 = std::chrono::steady_clock::now();
      Eigen::Index rr = 0;
      while (rr < std::min<Eigen::Index>(r, m) && eig.eigenvalues()[m - 1 - rr] > 1e-9 * eig.eigenvalues()[m - 1]) ++rr;
      Mat x(n, rr);
      for (Eigen::Index c = 0; c < rr; ++c)
        x.col(c) = k * eig.eigenvectors().col(m - 1 - c) / std::sqrt(eig.eigenvalues()[m - 1 - c]);
      char name[96];
      std::snprintf(name, sizeof name, "%s Nystrom+ PCA r=%ld", tag, static_cast<long>(rr));
      report(name, pca(x, d), secs(t0));
    }
    // Pivot MDS: C = −½ H_N Δ H_m (N × m), top-d left singular vectors via CᵀC.
    {
      auto t0 = std::chrono::steady_clock::now();
      Mat c = sq.transpose();  // N × m
      c.rowwise() -= c.colwise().mean();
      c.colwise() -= c.rowwise().mean().eval();
      c *= -0.5;
      const Eigen::SelfAdjointEigenSolver<Mat> e(c.transpose() * c);
      Mat u(n, d);
      Vec sigma(d), lam_uniform(d), lam_rayleigh(d), lam_nys(d);
      for (int q = 0; q < d; ++q) {
        sigma[q] = std::sqrt(e.eigenvalues()[m - 1 - q]);
        const Vec v = e.eigenvectors().col(m - 1 - q);
        u.col(q) = c * v / sigma[q];
        lam_uniform[q] = sigma[q] * std::sqrt(double(n) / double(m));
        Vec ul(m);
        for (Eigen::Index l = 0; l < m; ++l) ul[l] = u(L[l], q);
        lam_rayleigh[q] = sigma[q] * ul.dot(v) / ul.squaredNorm();
      }
      const double tt = secs(t0);
      std::printf("  pivot sigma:");
      for (int q = 0; q < d; ++q)
        std::printf(" %.4g (uniform %.4g, rayleigh %.4g)", sigma[q], lam_uniform[q], lam_rayleigh[q]);
      std::printf("\n");
      Mat y = u * lam_uniform.cwiseSqrt().asDiagonal();
      report((std::string(tag) + " pivot, λ=σ√(N/m)").c_str(), y, tt);
      y = u * lam_rayleigh.cwiseAbs().cwiseSqrt().asDiagonal();
      report((std::string(tag) + " pivot, λ from landmark rows").c_str(), y, tt);
      report((std::string(tag) + " pivot, U only (axes check)").c_str(), u, tt);
    }
  }
};
}  // namespace

int main(int argc, char** argv) {
  const long points = std::atol(arg(argc, argv, "--points", "8000"));
  const int m = std::atoi(arg(argc, argv, "--landmarks", "500"));
  const int samples = std::atoi(arg(argc, argv, "--samples", "100"));
  const int sequences = static_cast<int>(std::max(2L, points / samples));
  const Roll roll =
      swiss_roll_paths(sequences, samples, static_cast<unsigned>(std::atoi(arg(argc, argv, "--seed", "1"))),
                       std::atof(arg(argc, argv, "--height", "0")));
  StIsomapOptions o = perf::roll_options();
  if (std::string(arg(argc, argv, "--mode", "st")) == "spatial") o.mode = EmbeddingMode::spatial;
  StIsomapResult step1;
  const NeighborhoodGraph graph = st_isomap_graph(roll.points, roll.starts, o, step1);
  const GeodesicResult geo = geodesic_distances(graph);
  MdsOptions mds = o.mds_options();
  mds.dims = 6;
  const MdsResult ex = classical_mds(geo.distances, mds);
  std::printf("exact top eigenvalues:");
  for (Eigen::Index c = 0; c < ex.eigenvalues.size(); ++c) std::printf(" %.5g", ex.eigenvalues[c]);
  std::printf("\n");
  const Mat exact = ex.embedding.leftCols(2);
  Variants v{exact, 2};
  v.quick = std::atoi(arg(argc, argv, "--quick", "0")) != 0;
  const Eigen::Index n = graph.vertex_count();
  auto rows = [&](const std::vector<Eigen::Index>& L) {
    Mat dl(static_cast<Eigen::Index>(L.size()), n);
    for (size_t l = 0; l < L.size(); ++l) dl.row(static_cast<Eigen::Index>(l)) = geo.distances.row(L[l]).cast<double>();
    return dl;
  };
  {
    Mat dl;
    const std::vector<Eigen::Index> L = maxmin_landmarks(graph, m, 1, &dl);
    v.run(L, dl, "maxmin");
  }
  for (unsigned seed = 1; seed <= static_cast<unsigned>(std::atoi(arg(argc, argv, "--seeds", "6"))); ++seed) {
    std::mt19937_64 rng(seed);
    std::vector<Eigen::Index> all(static_cast<size_t>(n));
    for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<Eigen::Index>(i);
    std::shuffle(all.begin(), all.end(), rng);
    std::vector<Eigen::Index> L(all.begin(), all.begin() + m);
    std::string tag = "random s" + std::to_string(seed);
    v.run(L, rows(L), tag.c_str());
    // stratified: one uniformly in each of m equal index blocks
    std::vector<Eigen::Index> S;
    for (int l = 0; l < m; ++l) {
      const Eigen::Index lo = n * l / m, hi = n * (l + 1) / m;
      S.push_back(lo + static_cast<Eigen::Index>(rng() % static_cast<std::uint64_t>(hi - lo)));
    }
    tag = "strat s" + std::to_string(seed);
    v.run(S, rows(S), tag.c_str());
  }
  return 0;
}
