// `motionvocab isomap --input X.csv --output Y.csv [...]`: spatio-temporal Isomap (or plain
// Isomap, or PCA) of a point matrix whose rows are in temporal order, outside any archive.
// Input: CSV (no header, one point per row) or an HDF5 dataset `file.h5:/path`; sequence
// breaks from `--breaks B.csv` (indices where a new sequence starts). Output: one row per
// point, d columns, shortest round-trip digits (or `out.h5:/path`). `--summary` prints the
// run's summary as JSON on stdout.

#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "engine/numeric/stopwatch.hpp"
#include "engine/manifold/st_isomap.hpp"
#include "io/archive/archive_error.hpp"
#include "io/archive/dataset_matrix.hpp"
#include "io/archive/matrix_csv.hpp"
#include "io/motion/parse_error.hpp"
#include "jobs/cli/commands.hpp"

namespace mv::cli {

namespace {

using nlohmann::ordered_json;

struct IsomapArguments {
  std::string input;
  std::string output;
  std::string breaks;
  std::string mode = "st";
  std::string metric = "euclidean";
  double epsilon = 0.0;
  bool summary = false;
  /// Replace an existing output CSV, or an existing dataset of an output HDF5 file.
  bool force = false;
  StIsomapOptions options;
};

io::RowMatrixXd read_points(const std::string& spec) {
  const auto [file, path] = io::split_dataset_spec(spec);
  if (!file.empty()) return io::read_matrix_dataset(file, path);
  return io::read_matrix_csv(spec);
}

// Throws when `spec` names what exists and --force was not given: an output CSV, a dataset
// of an output HDF5 file, or a file in its place that is not HDF5.
void refuse_existing_output(const std::string& spec, bool force) {
  if (spec == "-") return;
  const auto [file, path] = io::split_dataset_spec(spec);
  if (file.empty()) {
    if (!force && std::filesystem::exists(spec))
      throw io::ParseError(spec, 0, "exists; not overwritten (--force replaces it)");
    return;
  }
  if (std::filesystem::exists(file) && io::has_matrix_dataset(file, path) && !force) {
    throw io::ArchiveError(file, path, "exists; not replaced (--force replaces it)");
  }
}

// An HDF5 output keeps the rest of its file; what exists is replaced only with --force.
void write_embedding(const std::string& spec, const Eigen::MatrixXd& embedding, bool force) {
  const io::RowMatrixXd rows = embedding;
  const auto [file, path] = io::split_dataset_spec(spec);
  if (!file.empty()) {
    io::write_matrix_dataset(file, path, rows, /*as_float32=*/false,
                             force ? io::ExistingDataset::replace : io::ExistingDataset::refuse);
  } else {
    io::write_matrix_csv(spec, rows);  // refuse_existing_output ran before the work
  }
}

ordered_json vector_json(const Eigen::VectorXd& v) {
  ordered_json a = ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

ordered_json sizes_json(const Components& c) {
  std::vector<Eigen::Index> sizes = c.sizes;
  std::sort(sizes.begin(), sizes.end(), std::greater<>());
  if (sizes.size() > 20) sizes.resize(20);
  return sizes;
}

/// -1 in a summary means "not run": shown as null.
ordered_json count_json(Eigen::Index value) { return value < 0 ? ordered_json() : ordered_json(value); }
ordered_json time_json(double value) { return value < 0 ? ordered_json() : ordered_json(value); }

ordered_json summary_json(const IsomapArguments& arguments, const StIsomapResult& result, double read_s, double write_s,
                          double total_s) {
  const StIsomapSummary& s = result.summary;
  const StIsomapOptions& o = arguments.options;
  ordered_json options = {{"mode", std::string(to_string(o.mode))},
                          {"neighborhood", std::string(to_string(o.neighborhood))},
                          {"k", o.k},
                          {"epsilon", o.epsilon},
                          {"metric", std::string(to_string(o.metric))},
                          {"dims", o.dims},
                          {"c_ctn", o.c_ctn},
                          {"c_atn", o.c_atn},
                          {"trivial_window", o.trivial_window},
                          {"join_components", o.join_components}};
  const std::size_t threads = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  return {{"input", arguments.input},
          {"output", arguments.output},
          {"status", std::string(to_string(s.status))},
          {"message", s.message},
          {"options", options},
          {"threads", threads},
          {"points", s.points},
          {"input_dims", s.input_dims},
          {"sequences", s.sequences},
          {"spatial_neighbors", count_json(s.spatial_neighbors)},
          {"wtn_edges", count_json(s.wtn_edges)},
          {"ctn",
           {{"pairs", count_json(s.ctn_pairs)},
            {"components", count_json(s.ctn_components)},
            {"largest_components", o.mode == EmbeddingMode::st ? sizes_json(result.ctn_components) : ordered_json()}}},
          {"graph",
           {{"edges", count_json(s.graph_edges)},
            {"components", count_json(s.graph_components)},
            {"component_sizes", s.graph_components > 0 ? sizes_json(result.graph_components) : ordered_json()},
            {"joining_links", count_json(s.joining_links)}}},
          {"eigensolver",
           {{"status", std::string(to_string(s.eigensolver.status))},
            {"iterations", count_json(s.eigensolver.iterations)},
            {"matrix_vector_products", count_json(s.eigensolver.matrix_vector_products)},
            {"lanczos_vectors", count_json(s.eigensolver.lanczos_vectors)}}},
          {"eigenvalues", vector_json(result.eigenvalues)},
          {"residual_variance", vector_json(result.residual_variance)},
          {"times_s",
           {{"read", read_s},
            {"neighbors", time_json(s.times.neighbors_s)},
            {"temporal_neighbors", time_json(s.times.temporal_neighbors_s)},
            {"graph", time_json(s.times.graph_s)},
            {"geodesics", time_json(s.times.geodesics_s)},
            {"eigensolve", time_json(s.times.eigensolve_s)},
            {"residual_variance", time_json(s.times.residual_variance_s)},
            {"write", time_json(write_s)},
            {"total", total_s}}}};
}

int run_isomap_command(IsomapArguments& arguments) {
  const auto start = std::chrono::steady_clock::now();
  StIsomapOptions& options = arguments.options;
  const auto mode = embedding_mode_from_string(arguments.mode);
  if (!mode) throw UsageError("--mode " + arguments.mode + ": expected st, spatial or pca");
  options.mode = *mode;
  std::string metric = arguments.metric;
  std::replace(metric.begin(), metric.end(), '-', '_');
  const auto parsed_metric = distance_metric_from_string(metric);
  if (!parsed_metric) {
    throw UsageError("--metric " + arguments.metric + ": expected euclidean or phase-space");
  }
  options.metric = *parsed_metric;
  if (arguments.epsilon > 0.0) {
    options.neighborhood = NeighborhoodType::epsilon_ball;
    options.epsilon = arguments.epsilon;
  }
  if (const std::string why = options.Validate(); !why.empty()) {
    throw UsageError("isomap: " + why);
  }
  if (arguments.output == "-" && arguments.summary) {
    throw UsageError("isomap: --output - and --summary both write to standard output; choose one");
  }

  io::RowMatrixXd points;
  std::vector<Eigen::Index> breaks;
  try {
    refuse_existing_output(arguments.output, arguments.force);  // before any work is done
    points = read_points(arguments.input);
    if (!arguments.breaks.empty()) {
      for (const long b : io::read_index_csv(arguments.breaks)) breaks.push_back(b);
    }
  } catch (const io::ParseError& e) {
    spdlog::error("{}", e.what());
    return kInputRejected;
  } catch (const io::ArchiveError& e) {
    spdlog::error("{}", e.what());
    return kInputRejected;
  }
  const double read_s = seconds_since(start);
  spdlog::debug("isomap: read {} points of dimension {} in {:.3f} s", points.rows(), points.cols(), read_s);

  StIsomapResult result;
  try {
    result = st_isomap(std::move(points), breaks, options);
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}: {}", arguments.input, e.what());
    return kInputRejected;
  }
  spdlog::info("{}", result.summary.BriefReport());

  int code = kOk;
  double write_s = -1;
  switch (result.summary.status) {
    case StIsomapStatus::ok: {
      const auto write_start = std::chrono::steady_clock::now();
      try {
        write_embedding(arguments.output, result.embedding, arguments.force);
      } catch (const io::ParseError& e) {
        spdlog::error("{}", e.what());
        return kInputRejected;
      } catch (const io::ArchiveError& e) {
        spdlog::error("{}", e.what());
        return kInputRejected;
      }
      write_s = seconds_since(write_start);
      break;
    }
    case StIsomapStatus::disconnected_graph:
      spdlog::error("{}: {}", arguments.input, result.summary.message);
      code = kInputRejected;
      break;
    default:
      spdlog::error("{}: {}", arguments.input, result.summary.message);
      code = kInternalError;
      break;
  }
  if (arguments.summary) {
    const std::string text = summary_json(arguments, result, read_s, write_s, seconds_since(start)).dump(2) + "\n";
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
  }
  return code;
}

}  // namespace

void add_isomap_command(CLI::App& app, GlobalOptions& globals, Action& action) {
  auto arguments = std::make_shared<IsomapArguments>();
  StIsomapOptions& o = arguments->options;
  CLI::App* command =
      app.add_subcommand("isomap", "Embed points given in temporal order with spatio-temporal Isomap (or Isomap, PCA)");
  command
      ->add_option("--input", arguments->input,
                   "Points, one per row: CSV without header (- = standard input), or an HDF5 dataset file.h5:/path")
      ->required();
  command
      ->add_option(
          "--output", arguments->output,
          "Embedding, one row per point (CSV, - = standard output, or file.h5:/path: added beside what the file holds)")
      ->required();
  command->add_flag("--force", arguments->force, "Replace an existing output CSV or dataset");
  CLI::Option* k = command->add_option("--k", o.k, "Nearest neighbours per point")->capture_default_str();
  command
      ->add_option("--epsilon", arguments->epsilon,
                   "Use an epsilon-ball of this radius instead of k nearest neighbours")
      ->excludes(k);
  command->add_option("--dims", o.dims, "Embedding dimensions")->capture_default_str();
  command->add_option("--mode", arguments->mode, "st (spatio-temporal), spatial (Isomap) or pca")
      ->capture_default_str();
  command->add_option("--c-ctn", o.c_ctn, "Distance divisor for common temporal neighbours")->capture_default_str();
  command->add_option("--c-atn", o.c_atn, "Distance divisor for adjacent temporal neighbours (negative: keep distance)")
      ->capture_default_str();
  command
      ->add_option("--trivial-window", o.trivial_window,
                   "Same-sequence points within this many rows are not spatial neighbours")
      ->capture_default_str();
  command->add_option("--breaks", arguments->breaks, "CSV of row indices where a new sequence starts");
  command->add_option("--metric", arguments->metric, "euclidean or phase-space")->capture_default_str();
  command->add_option("--velocity-weight", o.velocity_weight, "Weight of velocities in phase space")
      ->capture_default_str();
  command->add_flag("--join-components", o.join_components,
                    "Join a disconnected graph by the shortest links between components");
  command->add_flag("--summary", arguments->summary, "Print the run's summary as JSON on stdout");
  add_threads_option(*command, globals);
  command->callback([&action, arguments] { action = [arguments] { return run_isomap_command(*arguments); }; });
}

}  // namespace mv::cli
