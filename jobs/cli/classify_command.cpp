// `motionvocab classify`: the segments of new takes assigned to an archive's primitives.

#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include <sstream>

#include "io/archive/archive.hpp"
#include "io/motion/atomic_file.hpp"
#include "jobs/cli/commands.hpp"
#include "jobs/stages/classify_stage.hpp"

namespace mv::cli {

namespace {

std::string csv(const jobs::ClassifyResult& result) {
  std::ostringstream out;
  out << "input,start_frame,end_frame,primitive,distance,runner_up,runner_up_distance,confidence,nearest_rms_deg\n";
  for (const jobs::ClassifiedFile& f : result.files) {
    for (const jobs::ClassifiedSegment& s : f.segments) {
      const PrimitiveAssignment& a = s.assignment;
      out << fmt::format("{},{},{},{},{:.6g},{},{:.6g},{:.4f},{:.4g}\n", f.input, s.start, s.end, a.primitive,
                         a.distance, a.runner_up, a.runner_up_distance, a.confidence, s.nearest_rms_deg);
    }
  }
  return out.str();
}

void print_table(const jobs::ClassifyResult& result) {
  fmt::print("vocabulary {}: {} primitives over {} archived segments\n", result.vocabulary, result.primitive_count,
             result.archived_segments);
  for (const jobs::ClassifiedFile& f : result.files) {
    if (!f.error.empty()) {
      fmt::print("{}: not classified: {}\n", f.input, f.error);
      continue;
    }
    fmt::print("{}\n  {:>7} {:>7} {:>9} {:>10} {:>9} {:>10} {:>10} {:>12}\n", f.input, "start", "end", "primitive",
               "distance", "runner-up", "distance", "confidence", "nearest (deg)");
    for (const jobs::ClassifiedSegment& s : f.segments) {
      const PrimitiveAssignment& a = s.assignment;
      fmt::print("  {:>7} {:>7} {:>9} {:>10.4g} {:>9} {:>10.4g} {:>10.3f} {:>12.3g}\n", s.start, s.end, a.primitive,
                 a.distance, a.runner_up, a.runner_up_distance, a.confidence, s.nearest_rms_deg);
    }
  }
}

}  // namespace

void add_classify_command(CLI::App& app, GlobalOptions& globals, Action& action) {
  struct Options {
    std::string archive;
    jobs::ClassifyRequest request;
    std::string output;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "classify", "Segment new takes and assign each segment to a primitive of an archive's vocabulary");
  command->add_option("--archive", o->archive, "Archive (HDF5) with a derived vocabulary")->required();
  command->add_option("--input", o->request.inputs, "Capture files (.bvh, .amc)")->required();
  command->add_option("--vocabulary", o->request.vocabulary,
                      "_global (default: the archive-wide vocabulary) or a session name");
  command->add_option("--asf", o->request.asf, "ASF skeleton for AMC inputs");
  command->add_option("--amc-fps", o->request.amc_fps, "Frame rate of AMC inputs")->check(CLI::PositiveNumber);
  command->add_option("-o,--output", o->output, "Also write the assignments as CSV");
  command->add_flag("--json", o->json, "Print the result as JSON");
  add_threads_option(*command, globals);
  command->callback([o, &action] {
    action = [o]() -> int {
      const io::ArchiveReader archive(o->archive);
      jobs::ClassifyResult result;
      try {
        result = jobs::classify_files(archive, o->request);
      } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
      }
      if (!o->output.empty()) io::write_file_atomically(o->output, csv(result));
      if (o->json) {
        fmt::print("{}\n", result.ToJson().dump(2));
      } else {
        print_table(result);
      }
      for (const jobs::ClassifiedFile& f : result.files) {
        if (!f.error.empty()) return kInputRejected;
      }
      return kOk;
    };
  });
}

}  // namespace mv::cli
