#pragma once
// The shape every subcommand shares: a function that adds itself to the CLI11 app and
// leaves behind the action to run once the command line has parsed.

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "io/config/config.hpp"
#include "jobs/stages/usage_error.hpp"

namespace mv::cli {

/// Exit codes, as documented in the README.
enum ExitCode : int { kOk = 0, kUsageError = 1, kInputRejected = 2, kInternalError = 3 };

/// Options every command sees.
struct GlobalOptions {
  int verbosity = 0;
  bool quiet = false;
  std::string log_file;
  /// Worker threads for commands that compute; 0 = all cores.
  int threads = 0;
};

/// The action of the subcommand that was chosen; returns an exit code.
using Action = std::function<int()>;

/// Adds `--threads N` to a command that computes.
void add_threads_option(CLI::App& command, GlobalOptions& globals);

/// Thrown for a usage or configuration error the user must fix (exit code 1).
using jobs::UsageError;

/// Options of the commands that read a config: `--config FILE` and `--set key=value`.
struct ConfigOptions {
  std::string path;
  std::vector<std::string> overrides;
};

/// Adds `--config` and `--set` to a command.
void add_config_options(CLI::App& command, ConfigOptions& options);

/// The config the options name (defaults when no file), validated; a ConfigError
/// becomes a UsageError. Relative paths in a config file (inputs, asf, profiles,
/// manual_labels, output) are taken relative to the file's directory; `--set` values too.
io::Config load_command_config(const ConfigOptions& options);

}  // namespace mv::cli
