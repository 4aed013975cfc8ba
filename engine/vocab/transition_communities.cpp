#include "engine/vocab/transition_communities.hpp"

#include <stdexcept>
#include <string>

namespace mv {

namespace {

/// Gains below this are rounding, not structure (Q is a sum of shares of ΣW).
constexpr double kMinGain = 1e-12;

/// W = C + Cᵀ, checked.
Eigen::MatrixXd symmetrised(const Eigen::MatrixXi& counts) {
  if (counts.rows() != counts.cols()) {
    throw std::invalid_argument("transition_communities: counts are " + std::to_string(counts.rows()) + " x " +
                                std::to_string(counts.cols()) + "; expected square");
  }
  if (counts.size() > 0 && counts.minCoeff() < 0) throw std::invalid_argument("transition_communities: negative count");
  const Eigen::MatrixXd c = counts.cast<double>();
  return c + c.transpose();
}

/// Labels renumbered by each community's lowest member.
int renumber(std::vector<int>& community_of) {
  std::vector<int> id(community_of.size(), -1);
  int next = 0;
  for (int& c : community_of) {
    if (id[static_cast<size_t>(c)] < 0) id[static_cast<size_t>(c)] = next++;
    c = id[static_cast<size_t>(c)];
  }
  return next;
}

}  // namespace

double transition_modularity(const Eigen::MatrixXi& counts, const std::vector<int>& community_of) {
  const Eigen::MatrixXd w = symmetrised(counts);
  const double total = w.sum();
  if (total <= 0) return 0.0;
  const Eigen::Index p = w.rows();
  if (static_cast<Eigen::Index>(community_of.size()) != p) {
    throw std::invalid_argument("transition_modularity: " + std::to_string(community_of.size()) + " labels for " +
                                std::to_string(p) + " primitives");
  }
  const Eigen::VectorXd degree = w.rowwise().sum();
  double q = 0;
  for (Eigen::Index i = 0; i < p; ++i) {
    for (Eigen::Index j = 0; j < p; ++j) {
      if (community_of[static_cast<size_t>(i)] == community_of[static_cast<size_t>(j)]) {
        q += w(i, j) - degree(i) * degree(j) / total;
      }
    }
  }
  return q / total;
}

TransitionCommunities transition_communities(const Eigen::MatrixXi& counts) {
  const Eigen::MatrixXd w = symmetrised(counts);
  const Eigen::Index p = w.rows();
  TransitionCommunities out;
  out.community_of.resize(static_cast<size_t>(p));
  for (Eigen::Index i = 0; i < p; ++i) out.community_of[static_cast<size_t>(i)] = static_cast<int>(i);
  const double total = w.sum();
  if (total <= 0) {
    out.community_count = static_cast<int>(p);
    return out;
  }
  const Eigen::VectorXd degree = w.rowwise().sum();

  // Agglomeration over community-level weights m (between communities) and shares a.
  Eigen::MatrixXd m = w;
  Eigen::VectorXd a = degree / total;
  std::vector<bool> alive(static_cast<size_t>(p), true);
  std::vector<int>& community = out.community_of;
  for (;;) {
    double best = kMinGain;
    Eigen::Index bi = -1, bj = -1;
    for (Eigen::Index i = 0; i < p; ++i) {
      if (!alive[static_cast<size_t>(i)]) continue;
      for (Eigen::Index j = i + 1; j < p; ++j) {
        if (!alive[static_cast<size_t>(j)] || m(i, j) <= 0) continue;
        const double gain = 2 * (m(i, j) / total - a(i) * a(j));
        if (gain > best) {
          best = gain;
          bi = i;
          bj = j;
        }
      }
    }
    if (bi < 0) break;
    m.row(bi) += m.row(bj);
    m.col(bi) += m.col(bj);
    a(bi) += a(bj);
    alive[static_cast<size_t>(bj)] = false;
    for (int& c : community) {
      if (c == bj) c = static_cast<int>(bi);
    }
  }

  // Single-primitive moves: v leaves its community for the one where
  // ΔQ = 2/ΣW · [(k_v,B − k_v,A) − k_v (K_B − K_A) / ΣW] is largest (A without v).
  Eigen::VectorXd community_degree = Eigen::VectorXd::Zero(p);
  for (Eigen::Index v = 0; v < p; ++v) community_degree(community[static_cast<size_t>(v)]) += degree(v);
  for (bool moved = true; moved;) {
    moved = false;
    for (Eigen::Index v = 0; v < p; ++v) {
      if (degree(v) <= 0) continue;
      const int own = community[static_cast<size_t>(v)];
      Eigen::VectorXd link = Eigen::VectorXd::Zero(p);  // k_v,c without the self-loop
      for (Eigen::Index u = 0; u < p; ++u) {
        if (u != v) link(community[static_cast<size_t>(u)]) += w(v, u);
      }
      const double own_degree = community_degree(own) - degree(v);
      double best = kMinGain;
      int target = own;
      for (Eigen::Index c = 0; c < p; ++c) {
        if (c == own || link(c) <= 0) continue;
        const double gain = 2 / total * ((link(c) - link(own)) - degree(v) * (community_degree(c) - own_degree) / total);
        if (gain > best) {
          best = gain;
          target = static_cast<int>(c);
        }
      }
      if (target != own) {
        community_degree(own) -= degree(v);
        community_degree(target) += degree(v);
        community[static_cast<size_t>(v)] = target;
        moved = true;
      }
    }
  }
  out.community_count = renumber(community);
  out.modularity = transition_modularity(counts, community);
  return out;
}

}  // namespace mv
