// Ingest throughput on the bundled sample files: hash + parse (TBB) + the HDF5 write,
// commits and fsyncs included, into a fresh archive each iteration.
//   threads: 1, or every core.   sessions: "per_file" (the default, one commit per file)
//   or "grouped" (--session: one commit for everything), which isolates the commit cost.

#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <filesystem>

#include "io/archive/archive.hpp"
#include "jobs/ingest/ingest.hpp"

namespace {

namespace fs = std::filesystem;

std::uintmax_t sample_bytes() {
  std::uintmax_t bytes = 0;
  for (const auto& entry : fs::directory_iterator(MV_SAMPLE_DATA_DIR)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".bvh" || ext == ".amc") bytes += entry.file_size();
  }
  return bytes;
}

void BM_Ingest(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);
  const int threads = static_cast<int>(state.range(0));
  const bool grouped = state.range(1) != 0;
  tbb::global_control budget(tbb::global_control::max_allowed_parallelism, threads);
  const fs::path dir = fs::temp_directory_path() / ("mv_bench_ingest_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path archive = dir / "bench.h5";
  mv::jobs::IngestOptions options;
  options.inputs = {MV_SAMPLE_DATA_DIR};
  options.session = grouped ? "bench" : "";
  options.tool_version = "motionvocab bench";
  std::int64_t frames = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove(archive);
    state.ResumeTiming();
    mv::io::ArchiveWriter writer(archive.string(), options.tool_version);
    const mv::jobs::IngestSummary summary = mv::jobs::run_ingest(options, writer);
    if (summary.added != 4) state.SkipWithError("expected the 4 sample files to go in");
    frames += summary.frames_added;
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["input_MB_per_s"] = benchmark::Counter(
      static_cast<double>(sample_bytes()) * static_cast<double>(state.iterations()) / 1e6, benchmark::Counter::kIsRate);
  state.counters["archive_MB"] = static_cast<double>(fs::file_size(archive)) / 1e6;
  state.SetLabel(std::string(grouped ? "grouped" : "per_file") + ", " + std::to_string(threads) + " threads");
  fs::remove_all(dir);
}

void ThreadAndSessionArguments(benchmark::internal::Benchmark* benchmark) {
  const int all = tbb::info::default_concurrency();
  for (int grouped : {0, 1}) {
    benchmark->Args({1, grouped});
    if (all > 1) benchmark->Args({all, grouped});
  }
}

BENCHMARK(BM_Ingest)
    ->Apply(ThreadAndSessionArguments)
    ->ArgNames({"threads", "grouped"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
