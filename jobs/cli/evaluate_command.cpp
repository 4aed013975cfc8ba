// `motionvocab evaluate`: derived primitives and behaviors against labelled segments.

#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include "io/archive/vocabulary_store.hpp"
#include "jobs/cli/commands.hpp"
#include "jobs/stages/evaluate_vocabulary.hpp"
#include "jobs/stages/stage_stamp.hpp"

namespace mv::cli {

void add_evaluate_command(CLI::App& app, GlobalOptions& globals, Action& action) {
  struct Options {
    std::string archive;
    std::string labels;
    std::vector<std::string> sessions;
    bool json = false;
    jobs::EvaluateOptions evaluate;
  };
  auto o = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand("evaluate", "Score derived primitives and behaviors against labels");
  command->add_option("--archive", o->archive, "Archive (HDF5) with derived vocabularies")->required();
  command
      ->add_option("--labels", o->labels, "Labels CSV: session,start_frame,end_frame then label, or primitive,behavior")
      ->required();
  command->add_option("--session", o->sessions, "Only these sessions (default: every session the labels cover)");
  command->add_flag("--json", o->json, "Print JSON");
  command->add_flag("--baselines", o->evaluate.baselines,
                    "Also score spatial Isomap and PCA with the vocabulary's parameters and selection (derive.auto)");
  command->add_flag(
      "--sensitivity", o->evaluate.sensitivity,
      "Also derive again with each derive parameter one step either side of the value used "
      "(k +-1, c_ctn and c_atn x/÷ 2, separations x/÷ 1.5): scores and stability (ARI against the stored labels)");
  add_threads_option(*command, globals);
  command->callback([o, &action] {
    action = [o]() -> int {
      const io::ArchiveReader archive(o->archive);
      const io::LabelsFile labels = io::read_labels_csv(o->labels);
      nlohmann::json all = nlohmann::json::array();
      int rejected = 0;
      for (const std::string& session : jobs::select_sessions(archive, o->sessions)) {
        if (o->sessions.empty() && !io::has_vocabulary(archive, session)) continue;
        try {
          const jobs::SessionEvaluation e = jobs::evaluate_session(archive, session, labels, o->evaluate);
          all.push_back(jobs::to_json(e));
          if (o->json) continue;
          fmt::print("{}\n  {:<8} {:>10} {:>8} {:>7} {:>10} {:>8} {:>7} {:>7}\n", session, "method", "primitives",
                     "purity", "chance", "behaviors", "NMI", "ARI", "purity");
          for (const jobs::VocabularyScore& s : e.scores) {
            fmt::print("  {:<8} {:>10} {:>8.3f} {:>7.3f} {:>10} {:>8.3f} {:>7.3f} {:>7.3f}\n", s.method,
                       fmt::format("{} ({})", s.primitives.cluster_count, s.primitives.singleton_clusters),
                       s.primitives.purity, s.primitives.chance_purity, s.behaviors.cluster_count,
                       s.behaviors.normalized_mutual_information, s.behaviors.adjusted_rand_index, s.behaviors.purity);
          }
          if (!e.sensitivity.empty()) {
            fmt::print(
                "  sensitivity (one step either side of the parameters it was derived with)\n  {:<48} {:>8} {:>10} "
                "{:>8} "
                "{:>10} {:>7} {:>7} {:>10} {:>10}\n",
                "parameter", "value", "primitives", "purity", "behaviors", "NMI", "ARI", "stable P", "stable B");
            for (const jobs::SensitivityScore& s : e.sensitivity) {
              fmt::print(
                  "  {:<48} {:>8} {:>10} {:>8.3f} {:>10} {:>7.3f} {:>7.3f} {:>10.3f} {:>10.3f}\n", s.parameter,
                  fmt::format("{:g}", s.value),
                  fmt::format("{} ({})", s.score.primitives.cluster_count, s.score.primitives.singleton_clusters),
                  s.score.primitives.purity, s.score.behaviors.cluster_count,
                  s.score.behaviors.normalized_mutual_information, s.score.behaviors.adjusted_rand_index,
                  s.primitive_stability, s.behavior_stability);
            }
          }
        } catch (const jobs::NoLabelsError& e) {
          if (!o->sessions.empty()) {
            spdlog::error("{}: {}", session, e.what());
            ++rejected;
          }
        } catch (const std::invalid_argument& e) {  // e.g. a stored parameter a baseline cannot use
          spdlog::error("{}: {}", session, e.what());
          ++rejected;
        }
      }
      if (o->json) fmt::print("{}\n", all.dump(2));
      if (all.empty())
        throw UsageError("no session of " + o->archive + " has both a vocabulary and labels in " + o->labels);
      return rejected > 0 ? kInputRejected : kOk;
    };
  });
}

}  // namespace mv::cli
