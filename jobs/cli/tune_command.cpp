// `motionvocab tune --archive A.h5 --labels L.csv [--budget N] [--steps K] [--seed S] [-o best.yaml]`:
// derive parameters searched on labelled sessions, judged by leave-one-session-out
// cross-validation (jobs/stages/tune_vocabulary.hpp). Needs segmented sessions; writes
// nothing to the archive.

#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>

#include "jobs/cli/commands.hpp"
#include "jobs/stages/tune_vocabulary.hpp"

namespace mv::cli {

namespace {

double nmi(const jobs::TuneScore& s) { return s.behavior_nmi; }
double ari(const jobs::TuneScore& s) { return s.behavior_ari; }
double purity(const jobs::TuneScore& s) { return s.primitive_purity_over_chance; }

void print_report(const jobs::TuneResult& r) {
  fmt::print(
      "tune: {} labelled session(s), {} settings (#0 is the config's own, #1 with derive.auto flipped, #2 with "
      "the other behavior grouping)\n",
      r.sessions.size(), r.settings.size());
  if (r.folds.empty()) {
    fmt::print(
        "  one labelled session: no held-out estimate is possible; the scores below are in-sample (optimistic)\n");
  } else {
    fmt::print("  leave-one-session-out: the setting chosen on the other sessions, scored on the held-out one\n");
    fmt::print("  {:<24} {:>8} {:>13} {:>7} {:>15}\n", "held out", "setting", "behavior NMI", "ARI", "purity-chance");
    for (const jobs::TuneFold& f : r.folds) {
      fmt::print("  {:<24} {:>8} {:>13.3f} {:>7.3f} {:>15.3f}{}\n", f.held_out, fmt::format("#{}", f.chosen),
                 f.held_out_score.behavior_nmi, f.held_out_score.behavior_ari,
                 f.held_out_score.primitive_purity_over_chance, f.held_out_score.failed ? "  (failed: scored 0)" : "");
    }
    auto line = [&](const char* name, double (*of)(const jobs::TuneScore&)) {
      const jobs::TuneResult::Summary h = r.held_out(of);
      fmt::print("  held-out {:<14} {:.3f} ± {:.3f} (in-sample {:.3f})\n", name, h.mean, h.spread, r.in_sample(of));
    };
    line("behavior NMI", nmi);
    line("behavior ARI", ari);
    line("purity-chance", purity);
  }
  fmt::print("  the config's own (#0), in-sample: behavior NMI {:.3f}, ARI {:.3f}\n", r.in_sample(nmi, 0),
             r.in_sample(ari, 0));
  fmt::print("  chosen: setting #{} (best mean over all sessions; in-sample behavior NMI {:.3f}, ARI {:.3f})\n",
             r.chosen, r.in_sample(nmi), r.in_sample(ari));
  for (const auto& [key, value] : r.settings[static_cast<size_t>(r.chosen)].values)
    fmt::print("    {} = {:g}\n", key, value);
  if (r.settings.size() > 1) {
    fmt::print("  the config's own with derive.auto {} (#1), in-sample: behavior NMI {:.3f}, ARI {:.3f}\n",
               r.settings[1].options.auto_select ? "on" : "off", r.in_sample(nmi, 1), r.in_sample(ari, 1));
  }
  if (r.settings.size() > 2) {
    fmt::print("  the config's own with behavior_grouping {} (#2), in-sample: behavior NMI {:.3f}, ARI {:.3f}\n",
               to_string(r.settings[2].options.behavior_grouping), r.in_sample(nmi, 2), r.in_sample(ari, 2));
  }
}

}  // namespace

void add_tune_command(CLI::App& app, GlobalOptions& globals, Action& action) {
  struct Options {
    std::string archive;
    std::string labels;
    std::vector<std::string> sessions;
    std::string output;
    bool json = false;
    jobs::TuneOptions tune;
    ConfigOptions config;
  };
  auto o = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "tune", "Search derive parameters on labelled sessions, with leave-one-session-out cross-validation");
  command->add_option("--archive", o->archive, "Archive (HDF5) with segmented sessions")->required();
  command
      ->add_option("--labels", o->labels, "Labels CSV: session,start_frame,end_frame then label, or primitive,behavior")
      ->required();
  command->add_option("--session", o->sessions, "Only these sessions (default: every session the labels cover)");
  command->add_option("--budget", o->tune.budget, "Settings to try, the config's own included")
      ->check(CLI::PositiveNumber);
  command
      ->add_option("--steps", o->tune.steps, "Half-width of each parameter's grid around the config's value, in steps")
      ->check(CLI::PositiveNumber);
  command->add_option("--seed", o->tune.seed, "Seed of the settings drawn");
  command->add_option("-o,--output", o->output, "Write the config with the chosen derive parameters (YAML)");
  command->add_flag("--json", o->json, "Print JSON");
  add_config_options(*command, o->config);
  add_threads_option(*command, globals);
  command->callback([o, &action] {
    action = [o]() -> int {
      io::Config config = load_command_config(o->config);
      const io::ArchiveReader archive(o->archive);
      const io::LabelsFile labels = io::read_labels_csv(o->labels);
      const std::vector<std::string> sessions = jobs::labelled_sessions(archive, labels, o->sessions);
      if (sessions.empty()) throw UsageError("no session of " + o->archive + " is covered by " + o->labels);
      const jobs::TuneResult result = jobs::tune_vocabulary(archive, sessions, labels, config, o->tune);
      if (o->json) {
        fmt::print("{}\n", jobs::to_json(result).dump(2));
      } else {
        print_report(result);
      }
      if (!o->output.empty()) {
        VocabularyOptions chosen = result.settings[static_cast<size_t>(result.chosen)].options;
        chosen.sampling = config.derive.sampling;  // tuning derived with one sample
        config.derive = chosen;
        std::ofstream out(o->output);
        out << "# motionvocab tune: derive parameters chosen on " << sessions.size() << " labelled session(s) of "
            << o->archive << "\n"
            << io::config_yaml(config);
        if (!out) throw std::runtime_error("cannot write " + o->output);
        spdlog::info("wrote {}", o->output);
      }
      return kOk;
    };
  });
}

}  // namespace mv::cli
