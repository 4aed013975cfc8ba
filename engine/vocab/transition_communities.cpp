#include "engine/vocab/transition_communities.hpp"

#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace mv {

namespace {

/// Gains below this are rounding, not structure (Q is a sum of shares of ΣW).
constexpr double kMinGain = 1e-12;

/// W = C + Cᵀ as adjacency lists (neighbours in increasing order, the self-loop left out)
/// with every primitive's degree and ΣW: transition graphs are sparse (a primitive has a few
/// successors), so global vocabularies of thousands of primitives stay cheap.
struct TransitionGraph {
  std::vector<std::vector<std::pair<int, double>>> neighbours;
  std::vector<double> degree;
  double total = 0;
};

TransitionGraph transition_graph(const Eigen::MatrixXi& counts) {
  if (counts.rows() != counts.cols()) {
    throw std::invalid_argument("transition_communities: counts are " + std::to_string(counts.rows()) + " x " +
                                std::to_string(counts.cols()) + "; expected square");
  }
  if (counts.size() > 0 && counts.minCoeff() < 0) throw std::invalid_argument("transition_communities: negative count");
  const int p = static_cast<int>(counts.rows());
  TransitionGraph g;
  g.neighbours.resize(static_cast<size_t>(p));
  g.degree.assign(static_cast<size_t>(p), 0.0);
  for (int i = 0; i < p; ++i) {
    for (int j = 0; j < p; ++j) {
      const double w = static_cast<double>(counts(i, j)) + static_cast<double>(counts(j, i));
      if (w == 0) continue;
      g.degree[static_cast<size_t>(i)] += w;
      if (j != i) g.neighbours[static_cast<size_t>(i)].emplace_back(j, w);
    }
    g.total += g.degree[static_cast<size_t>(i)];
  }
  return g;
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

double modularity(const TransitionGraph& g, const Eigen::MatrixXi& counts, const std::vector<int>& community_of) {
  if (g.total <= 0) return 0.0;
  std::map<int, double> inside, degree;
  for (size_t i = 0; i < community_of.size(); ++i) {
    const int c = community_of[i];
    degree[c] += g.degree[i];
    inside[c] += 2.0 * counts(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));  // the self-loop of W
    for (const auto& [j, w] : g.neighbours[i]) {
      if (community_of[static_cast<size_t>(j)] == c) inside[c] += w;
    }
  }
  double q = 0;
  for (const auto& [c, k] : degree) q += inside[c] / g.total - (k / g.total) * (k / g.total);
  return q;
}

}  // namespace

double transition_modularity(const Eigen::MatrixXi& counts, const std::vector<int>& community_of) {
  const TransitionGraph g = transition_graph(counts);
  if (static_cast<Eigen::Index>(community_of.size()) != counts.rows()) {
    throw std::invalid_argument("transition_modularity: " + std::to_string(community_of.size()) + " labels for " +
                                std::to_string(counts.rows()) + " primitives");
  }
  return modularity(g, counts, community_of);
}

TransitionCommunities transition_communities(const Eigen::MatrixXi& counts) {
  const TransitionGraph g = transition_graph(counts);
  const int p = static_cast<int>(counts.rows());
  TransitionCommunities out;
  std::vector<int>& community = out.community_of;
  community.resize(static_cast<size_t>(p));
  for (int i = 0; i < p; ++i) community[static_cast<size_t>(i)] = i;
  if (g.total <= 0) {
    out.community_count = p;
    return out;
  }

  // Agglomeration: weights between communities (ordered, so the scan and its ties are the
  // same on every run) and each community's share of ΣW.
  std::vector<std::map<int, double>> links(static_cast<size_t>(p));
  std::vector<double> share(static_cast<size_t>(p));
  std::vector<std::vector<int>> members(static_cast<size_t>(p));
  for (int i = 0; i < p; ++i) {
    for (const auto& [j, w] : g.neighbours[static_cast<size_t>(i)]) links[static_cast<size_t>(i)][j] = w;
    share[static_cast<size_t>(i)] = g.degree[static_cast<size_t>(i)] / g.total;
    members[static_cast<size_t>(i)] = {i};
  }
  for (;;) {
    double best = kMinGain;
    int bi = -1, bj = -1;
    for (int i = 0; i < p; ++i) {
      for (const auto& [j, w] : links[static_cast<size_t>(i)]) {
        if (j <= i) continue;
        const double gain = 2 * (w / g.total - share[static_cast<size_t>(i)] * share[static_cast<size_t>(j)]);
        if (gain > best) {
          best = gain;
          bi = i;
          bj = j;
        }
      }
    }
    if (bi < 0) break;
    std::map<int, double>& into = links[static_cast<size_t>(bi)];
    for (const auto& [k, w] : links[static_cast<size_t>(bj)]) {
      std::map<int, double>& other = links[static_cast<size_t>(k)];
      other.erase(bj);
      if (k == bi) continue;
      into[k] += w;
      other[bi] += w;
    }
    into.erase(bj);
    links[static_cast<size_t>(bj)].clear();
    share[static_cast<size_t>(bi)] += share[static_cast<size_t>(bj)];
    for (const int v : members[static_cast<size_t>(bj)]) community[static_cast<size_t>(v)] = bi;
    std::vector<int>& absorbed = members[static_cast<size_t>(bj)];
    members[static_cast<size_t>(bi)].insert(members[static_cast<size_t>(bi)].end(), absorbed.begin(), absorbed.end());
    absorbed.clear();
  }

  // Single-primitive moves: v leaves its community A for the neighbouring one B where
  // ΔQ = 2/ΣW · [(k_v,B − k_v,A) − k_v (K_B − K_A) / ΣW] is largest (A without v).
  std::vector<double> community_degree(static_cast<size_t>(p), 0.0);
  for (int v = 0; v < p; ++v)
    community_degree[static_cast<size_t>(community[static_cast<size_t>(v)])] += g.degree[static_cast<size_t>(v)];
  for (bool moved = true; moved;) {
    moved = false;
    for (int v = 0; v < p; ++v) {
      const double k_v = g.degree[static_cast<size_t>(v)];
      if (k_v <= 0) continue;
      const int own = community[static_cast<size_t>(v)];
      std::map<int, double> link;  // k_v,c without the self-loop
      for (const auto& [u, w] : g.neighbours[static_cast<size_t>(v)]) link[community[static_cast<size_t>(u)]] += w;
      const double own_link = link.count(own) ? link[own] : 0.0;
      const double own_degree = community_degree[static_cast<size_t>(own)] - k_v;
      double best = kMinGain;
      int target = own;
      for (const auto& [c, k_vc] : link) {
        if (c == own) continue;
        const double gain =
            2 / g.total * ((k_vc - own_link) - k_v * (community_degree[static_cast<size_t>(c)] - own_degree) / g.total);
        if (gain > best) {
          best = gain;
          target = c;
        }
      }
      if (target != own) {
        community_degree[static_cast<size_t>(own)] -= k_v;
        community_degree[static_cast<size_t>(target)] += k_v;
        community[static_cast<size_t>(v)] = target;
        moved = true;
      }
    }
  }
  out.community_count = renumber(community);
  out.modularity = modularity(g, counts, community);
  return out;
}

}  // namespace mv
