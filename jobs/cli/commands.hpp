#pragma once
// Registration of every subcommand. Each adds its options to `app` and, when chosen,
// stores its action in `action`.

#include "jobs/cli/command.hpp"

namespace mv::cli {

void add_ingest_command(CLI::App& app, GlobalOptions& globals, Action& action);
void add_inspect_command(CLI::App& app, GlobalOptions& globals, Action& action);
void add_config_command(CLI::App& app, GlobalOptions& globals, Action& action);
void add_segment_command(CLI::App& app, GlobalOptions& globals, Action& action);
void add_derive_command(CLI::App& app, GlobalOptions& globals, Action& action);
void add_synth_command(CLI::App& app, GlobalOptions& globals, Action& action);
void add_evaluate_command(CLI::App& app, GlobalOptions& globals, Action& action);
void add_tune_command(CLI::App& app, GlobalOptions& globals, Action& action);
void add_isomap_command(CLI::App& app, GlobalOptions& globals, Action& action);
void add_generate_command(CLI::App& app, GlobalOptions& globals, Action& action);
void add_evaluate_segments_command(CLI::App& app, GlobalOptions& globals, Action& action);
void add_report_command(CLI::App& app, GlobalOptions& globals, Action& action);
void add_run_command(CLI::App& app, GlobalOptions& globals, Action& action);
void add_classify_command(CLI::App& app, GlobalOptions& globals, Action& action);

}  // namespace mv::cli
