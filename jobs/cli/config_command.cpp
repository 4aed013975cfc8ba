// `motionvocab config`: print the documented defaults, or check a config file.

#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include "io/config/config.hpp"
#include "io/config/field_reader.hpp"
#include "jobs/cli/commands.hpp"

namespace mv::cli {

void add_config_command(CLI::App& app, GlobalOptions&, Action& action) {
  CLI::App* command = app.add_subcommand("config", "Print the default config or check a config file");
  auto print_defaults = std::make_shared<bool>(false);
  auto check = std::make_shared<std::string>();
  auto overrides = std::make_shared<std::vector<std::string>>();
  command->add_flag("--print-defaults", *print_defaults, "Print every key with its default and a comment");
  command->add_option("--check", *check,
                      "Validate this config file (- = standard input; exit 1 with the key path on error)");
  command->add_option("--set", *overrides, "Override a key: key.path=value (with --check)");
  command->callback([=, &action] {
    action = [=]() -> int {
      if (*print_defaults) {
        fmt::print("{}", io::default_config_yaml());
        return kOk;
      }
      if (check->empty()) throw UsageError("config: give --print-defaults or --check FILE");
      try {
        io::load_config(*check, *overrides);
      } catch (const io::ConfigError& e) {
        spdlog::error("{}", e.what());
        return kUsageError;
      }
      fmt::print("{}: ok\n", *check == "-" ? std::string("standard input") : *check);
      return kOk;
    };
  });
}

}  // namespace mv::cli
