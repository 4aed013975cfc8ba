#include "jobs/cli/command.hpp"

namespace mv::cli {

void add_threads_option(CLI::App& command, GlobalOptions& globals) {
  command.add_option("--threads", globals.threads, "Worker threads (0 = all cores)")
      ->check(CLI::NonNegativeNumber);
}

}  // namespace mv::cli
