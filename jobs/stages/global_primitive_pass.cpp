#include "jobs/stages/global_primitive_pass.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string_view>
#include <system_error>

#include "engine/manifold/st_isomap_update.hpp"
#include "io/archive/archive_error.hpp"
#include "io/archive/geodesic_file.hpp"
#include "io/archive/sha256.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "jobs/stages/global_derive_stage.hpp"

namespace mv::jobs {

namespace {

// Tiles of the kept file, and rows per copy from memory into it.
constexpr Eigen::Index kTile = 256;

struct Prior {
  std::unique_ptr<io::Hdf5GeodesicStore> store;
  Eigen::MatrixXd embedding;
  std::optional<NeighborhoodGraph> graph;  // rebuilt by the update when absent
};

std::string temporary_path(const std::string& kept_path) { return kept_path + ".new"; }

// SHA-256 (hex) of each row's doubles: computed once per derive and shared by the prior's
// check (its first rows) and the new provenance (all rows).
std::vector<std::string> row_digests(const PointMatrix& points) {
  std::vector<std::string> digests(static_cast<size_t>(points.rows()));
  Eigen::RowVectorXd row(points.cols());
  for (Eigen::Index r = 0; r < points.rows(); ++r) {
    row = points.row(r);
    digests[static_cast<size_t>(r)] =
        io::sha256_hex(std::string_view(reinterpret_cast<const char*>(row.data()), sizeof(double) * row.size()));
  }
  return digests;
}

std::string prefix_sha256(const std::vector<std::string>& digests, Eigen::Index cols,
                          const std::vector<Eigen::Index>& starts, Eigen::Index rows) {
  std::string all;
  for (Eigen::Index r = 0; r < rows; ++r) all += digests[static_cast<size_t>(r)];
  // append, not operator+: GCC 12's -Wrestrict misfires on "|" + std::to_string(...)
  for (const Eigen::Index s : starts) {
    if (s < rows) all.append("|").append(std::to_string(s));
  }
  all.append("|").append(std::to_string(rows)).append("x").append(std::to_string(cols));
  return io::sha256_hex(all);
}

}  // namespace

std::string prefix_sha256(const PointMatrix& points, const std::vector<Eigen::Index>& starts, Eigen::Index rows) {
  return prefix_sha256(row_digests(points.topRows(rows)), points.cols(), starts, rows);
}

GlobalPrimitivePass::GlobalPrimitivePass(const io::ArchiveReader& archive, std::string kept_path,
                                         std::string params_hash, Eigen::Index in_memory_max)
    : archive_(archive),
      kept_path_(std::move(kept_path)),
      params_hash_(std::move(params_hash)),
      in_memory_max_(in_memory_max) {}

GlobalPrimitivePass::~GlobalPrimitivePass() = default;

StIsomapResult GlobalPrimitivePass::operator()(PointMatrix points, const std::vector<Eigen::Index>& starts,
                                               const StIsomapOptions& options) {
  const Eigen::Index n = points.rows();
  geodesics_.reset();
  prior_points_ = 0;
  if (options.mode == EmbeddingMode::pca || options.method_for(n) == GeodesicMethod::landmark) {
    update_ = "full: the landmark method (or PCA) has no N x N geodesics to keep";
    return st_isomap(std::move(points), starts, options);
  }
  const std::vector<std::string> digests = row_digests(points);
  Prior prior;
  const std::string why_not = [&]() -> std::string {
    std::error_code error;
    if (!std::filesystem::exists(kept_path_, error)) return "no kept geodesics yet";
    try {
      prior.store = io::Hdf5GeodesicStore::open(kept_path_);
    } catch (const io::ArchiveError& e) {
      return std::string("the kept file cannot be read (") + e.what() + ")";
    }
    const nlohmann::json p = nlohmann::json::parse(prior.store->provenance(), nullptr, false);
    if (!p.is_object() || !p.contains("points") || !p.contains("vocabulary_input_hash")) {
      return "the kept file has no readable provenance";
    }
    const Eigen::Index old_n = p.value("points", Eigen::Index{0});
    if (p.value("params_hash", "") != params_hash_) return "the parameters changed since the geodesics were kept";
    if (!io::has_vocabulary(archive_, kGlobalVocabulary)) return "no global vocabulary is stored";
    const io::StoredPrimitiveEmbedding stored = io::read_primitive_embedding(archive_, kGlobalVocabulary);
    if (stored.stamp.input_hash != p.value("vocabulary_input_hash", "")) {
      return "the kept geodesics are not those of the stored vocabulary (an interrupted derive?)";
    }
    if (old_n != prior.store->points() || stored.embedding.rows() != old_n || stored.embedding.cols() != options.dims ||
        p.value("k", -1) != options.k) {
      return "the kept geodesics (" + std::to_string(prior.store->points()) +
             " points, k = " + std::to_string(p.value("k", -1)) + ") do not fit the stored embedding (" +
             std::to_string(stored.embedding.rows()) + " x " + std::to_string(stored.embedding.cols()) +
             ") or this pass (k = " + std::to_string(options.k) + ", " + std::to_string(options.dims) + " dimensions)";
    }
    if (old_n >= n)
      return "no segments were appended (" + std::to_string(old_n) + " kept, " + std::to_string(n) + " now)";
    const bool starts_there = std::find(starts.begin(), starts.end(), old_n) != starts.end();
    if (!starts_there || prefix_sha256(digests, points.cols(), starts, old_n) != p.value("input_sha256", "")) {
      return "the earlier sessions' segments are not the first " + std::to_string(old_n) + " of this input";
    }
    prior.embedding = stored.embedding;
    prior.graph = prior.store->read_graph();
    return "";
  }();

  nlohmann::json provenance = {{"what", "geodesics of the global vocabulary's primitive pass (motionvocab)"},
                               {"points", n},
                               {"input_sha256", prefix_sha256(digests, points.cols(), starts, n)},
                               {"params_hash", params_hash_},
                               {"k", options.k},
                               {"dims", options.dims}};
  provenance_ = provenance.dump();
  StIsomapResult result;
  if (why_not.empty()) {
    const Eigen::Index old_n = prior.store->points();
    const NeighborhoodGraph* prior_graph = prior.graph ? &*prior.graph : nullptr;
    if (n <= in_memory_max_) {
      // In memory the kept rows are read once and updated where they lie: a fresh N × N
      // would cost more to touch and fill than the update itself.
      GeodesicMatrix old_rows(old_n, old_n);
      prior.store->read_block(0, 0, old_rows);
      auto appended = std::make_unique<AppendedGeodesicStore>(std::move(old_rows));
      result = st_isomap_update(std::move(points), starts, options, {nullptr, prior.embedding, prior_graph}, *appended,
                                &graph_);
      geodesics_ = std::move(appended);
    } else {
      geodesics_ = std::make_unique<io::Hdf5GeodesicStore>(temporary_path(kept_path_), n, kTile);
      result = st_isomap_update(std::move(points), starts, options, {prior.store.get(), prior.embedding, prior_graph},
                                *geodesics_, &graph_);
    }
    prior_points_ = old_n;
    update_ =
        "incremental: " + std::to_string(old_n) + " of " + std::to_string(n) + " segments from the kept geodesics" +
        (prior.graph ? "" : " (their graph rebuilt)") +
        (result.summary.prior_geodesics_recomputed
             ? "; every geodesic row computed afresh (most sampled rows would have run again), the eigensolve warm"
             : "");
  } else {
    if (n <= in_memory_max_) {
      geodesics_ = std::make_unique<MemoryGeodesicStore>(n);
    } else {
      geodesics_ = std::make_unique<io::Hdf5GeodesicStore>(temporary_path(kept_path_), n, kTile);
    }
    result = st_isomap_keeping(std::move(points), starts, options, *geodesics_, &graph_);
    update_ = "full: " + why_not;
  }
  spdlog::info("global primitive pass {} ({:.2f} s)", update_, result.summary.times.total_s);
  return result;
}

void GlobalPrimitivePass::keep(const std::string& vocabulary_input_hash) {
  std::error_code error;
  if (!geodesics_) {  // nothing to keep: a stale file would only mislead
    std::filesystem::remove(kept_path_, error);
    return;
  }
  nlohmann::json provenance = nlohmann::json::parse(provenance_);
  provenance["vocabulary_input_hash"] = vocabulary_input_hash;
  const std::string temporary = temporary_path(kept_path_);
  if (auto* file = dynamic_cast<io::Hdf5GeodesicStore*>(geodesics_.get())) {
    file->write_graph(graph_);
    file->keep_with(provenance.dump());
  } else {  // in memory (whole, or an append's two parts)
    const Eigen::Index n = geodesics_->points();
    io::Hdf5GeodesicStore copy(temporary, n, kTile);
    GeodesicMatrix rows;
    for (Eigen::Index first = 0; first < n; first += kTile) {
      rows.resize(std::min(kTile, n - first), n);
      geodesics_->read_block(first, 0, rows);
      copy.write_rows(first, rows);
    }
    copy.write_graph(graph_);
    copy.keep_with(provenance.dump());
  }
  geodesics_.reset();
  std::filesystem::rename(temporary, kept_path_, error);
  if (error) throw io::ArchiveError(kept_path_, "", "cannot replace the kept geodesics: " + error.message());
}

}  // namespace mv::jobs
