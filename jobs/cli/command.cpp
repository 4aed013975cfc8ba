#include "jobs/cli/command.hpp"

#include "io/config/field_reader.hpp"

namespace mv::cli {

void add_threads_option(CLI::App& command, GlobalOptions& globals) {
  command.add_option("--threads", globals.threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
}

void add_config_options(CLI::App& command, ConfigOptions& options) {
  command.add_option("--config", options.path, "Experiment config (YAML); defaults when absent");
  command.add_option("--set", options.overrides, "Override a config key: key.path=value (repeatable)");
}

io::Config load_command_config(const ConfigOptions& options) {
  try {
    return options.path.empty() ? io::parse_config("", "defaults", options.overrides)
                                : io::load_config(options.path, options.overrides);
  } catch (const io::ConfigError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace mv::cli
