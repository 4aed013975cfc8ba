#pragma once
// A request the user must fix (an unknown session, a bad option or config value): the CLI
// reports it and exits with code 1. Stages throw it; the CLI (jobs/cli) catches it.

#include <stdexcept>

namespace mv::jobs {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace mv::jobs
