#include "jobs/pipeline/global_step.hpp"

#include <chrono>
#include <string>
#include <vector>

#include "io/archive/archive_layout.hpp"
#include "jobs/stages/global_derive_stage.hpp"

namespace mv::jobs {

io::RunSession global_step(io::ArchiveWriter& archive, const io::Config& config, bool force, bool stopped) {
  io::RunSession run;
  run.session = kGlobalVocabulary;
  // The session stages in their provenance order; only derive applies.
  const auto stages = [](const io::RunStage& derive) {
    return std::vector<io::RunStage>{
        {"ingest", "n/a", 0.0, ""}, {"segment", "n/a", 0.0, ""}, derive, {"synth", "n/a", 0.0, ""}};
  };
  io::RunStage stage{"derive", "stopped", 0.0, ""};
  if (stopped) {
    run.stages = stages(stage);
    return run;
  }
  const auto start = std::chrono::steady_clock::now();
  const StageSummary summary = run_global_derive_stage(archive, config, force);
  stage.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string root = io::layout::vocab_path(kGlobalVocabulary);
  if (summary.done + summary.skipped > 0) {
    stage.status = summary.done > 0 ? "done" : "skipped";
    run.primitives = static_cast<int>(archive.read_attribute<std::int64_t>(root, "primitive_count"));
    run.behaviors = static_cast<int>(archive.read_attribute<std::int64_t>(root, "behavior_count"));
    run.segments = static_cast<int>(archive.read_array<std::int32_t>(root + "/primitive_of").values.size());
    stage.message = "method " + archive.read_attribute<std::string>(root, "primitive_method") + " / " +
                    archive.read_attribute<std::string>(root, "behavior_method");
    // Sessions left out (no segments, other DOFs) are reported beside the method.
    for (const std::string& why : summary.failures) stage.message += "; left out " + why;
  } else {
    stage.status = "failed";
    for (const std::string& why : summary.failures) stage.message += (stage.message.empty() ? "" : "; ") + why;
  }
  run.stages = stages(stage);
  return run;
}

}  // namespace mv::jobs
