#include "jobs/cli/command.hpp"

#include <filesystem>

#include "io/config/field_reader.hpp"

namespace mv::cli {

void add_threads_option(CLI::App& command, GlobalOptions& globals) {
  command.add_option("--threads", globals.threads, "Worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
}

void add_config_options(CLI::App& command, ConfigOptions& options) {
  command.add_option("--config", options.path, "Experiment config (YAML); defaults when absent");
  command.add_option("--set", options.overrides, "Override a config key: key.path=value (repeatable)");
}

namespace {

/// A config's relative paths name files beside the config, wherever it is run from.
void resolve_relative_paths(io::Config& config, const std::filesystem::path& base) {
  auto resolve = [&](std::string& path) {
    if (!path.empty() && std::filesystem::path(path).is_relative()) path = (base / path).lexically_normal().string();
  };
  for (std::string& input : config.ingest.inputs) resolve(input);
  resolve(config.ingest.asf);
  for (std::string& profile : config.segment.profiles) resolve(profile);
  resolve(config.segment.manual_labels);
  resolve(config.output);
}

}  // namespace

io::Config load_command_config(const ConfigOptions& options) {
  try {
    if (options.path.empty()) return io::parse_config("", "defaults", options.overrides);
    io::Config config = io::load_config(options.path, options.overrides);
    resolve_relative_paths(config, std::filesystem::absolute(options.path).parent_path());
    return config;
  } catch (const io::ConfigError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace mv::cli
