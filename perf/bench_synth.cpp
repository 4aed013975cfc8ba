// Motion synthesis (paper §5) on a real vocabulary: 500 frames at 30 Hz from each
// behavior of the vocabulary derived (default parameters) from data/sample/86_01.amc, with
// the shipped synth defaults (blended seams, going on past dead ends) and the whole body.
// The archive is built, the vocabulary derived and read and the body curves made once,
// outside the timing; only synthesize() is timed. Target: <= 5 ms per 500-frame stream.

#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <stdexcept>

#include "engine/synth/synthesis.hpp"
#include "io/archive/archive.hpp"
#include "io/archive/vocabulary_store.hpp"
#include "jobs/ingest/ingest.hpp"
#include "jobs/stages/derive_stage.hpp"
#include "jobs/stages/segment_stage.hpp"
#include "jobs/stages/synth_stage.hpp"

namespace {

namespace fs = std::filesystem;

struct Source {
  mv::io::StoredVocabulary stored;
  mv::SynthesisBody body;
};

// The 86_01 vocabulary and body curves, derived on first use: ingest, segment, derive into
// a scratch archive.
const Source& vocabulary_86_01() {
  static const std::unique_ptr<Source> source = [] {
    spdlog::set_level(spdlog::level::warn);
    const fs::path dir = fs::temp_directory_path() / ("mv_bench_synth_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string archive = (dir / "bench.h5").string();
    const mv::io::Config config;
    {
      mv::io::ArchiveWriter writer(archive, "motionvocab bench");
      mv::jobs::IngestOptions ingest;
      ingest.inputs = {std::string(MV_SAMPLE_DATA_DIR) + "/86_01.amc"};
      ingest.tool_version = "motionvocab bench";
      if (mv::jobs::run_ingest(ingest, writer).added != 1) throw std::runtime_error("ingest of 86_01.amc failed");
      if (mv::jobs::run_segment_stage(writer, config, {}, false).failed != 0)
        throw std::runtime_error("segment failed");
      if (mv::jobs::run_derive_stage(writer, config, {}, false).failed != 0) throw std::runtime_error("derive failed");
    }
    auto out = std::make_unique<Source>();
    {
      const mv::io::ArchiveReader reader(archive);
      out->stored = mv::io::read_vocabulary(reader, "86_01");
      const std::vector<mv::Motion> streams = {reader.read_motion("86_01", "86_01")};
      out->body = mv::jobs::synthesis_body(streams, out->stored.origin, out->stored.normalized_frames);
    }
    fs::remove_all(dir);
    return out;
  }();
  return *source;
}

// One 500-frame stream per iteration, the behavior cycling over all of them and the seed
// changing, so the time is an average over behaviors and draws.
void BM_Synthesize(benchmark::State& state) {
  const Source& source = vocabulary_86_01();
  const mv::io::StoredVocabulary& stored = source.stored;
  const int behaviors = static_cast<int>(stored.vocabulary.behaviors.size());
  mv::SynthesisOptions options = mv::io::SynthConfig{}.options;
  options.frames = static_cast<int>(state.range(0));
  options.fps = 30.0;
  std::int64_t frames = 0, early = 0, iteration = 0;
  for (auto _ : state) {
    options.behaviors = {static_cast<int>(iteration % behaviors)};
    options.seed = static_cast<std::uint64_t>(iteration++);
    const mv::Synthesis synthesis = mv::synthesize(stored.vocabulary, stored.normalized_frames, options, &source.body);
    frames += synthesis.frames.rows();
    early += synthesis.stop == mv::SynthesisStop::no_candidates;
    benchmark::DoNotOptimize(synthesis.frames.data());
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["stopped_early"] =
      static_cast<double>(early) / static_cast<double>(std::max<std::int64_t>(1, iteration));
  state.SetLabel(std::to_string(behaviors) + " behaviors, " + std::to_string(stored.vocabulary.primitives.size()) +
                 " primitives");
}
BENCHMARK(BM_Synthesize)->Arg(500)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
