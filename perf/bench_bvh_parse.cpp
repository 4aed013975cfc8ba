// BVH parse throughput on the bundled CMU files: single-threaded MB/s per file (the text
// is in memory, so this is the parser alone), a parallel multi-file parse at 1 and 2
// threads (aggregate MB/s), and the writer for comparison.
//
//   build-*/perf/bench_bvh_parse --benchmark_min_time=1

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <map>
#include <string>
#include <vector>

#include "io/motion/bvh.hpp"
#include "io/motion/motion_file.hpp"

namespace {

const std::vector<std::string> kSampleFiles = {"14_07.bvh", "05_01.bvh", "cmu-13_26.bvh"};

/// File bytes, read once per process.
const std::string& sample_text(const std::string& name) {
  static std::map<std::string, std::string> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache.emplace(name, mv::io::read_file_bytes(std::string(MV_SAMPLE_DATA_DIR) + "/" + name)).first;
  return it->second;
}

void BM_ParseBvh(benchmark::State& state, const std::string& name) {
  const std::string& text = sample_text(name);
  for (auto _ : state) {
    mv::Motion motion = mv::io::parse_bvh(text, name);
    benchmark::DoNotOptimize(motion.frames.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(text.size()));
}
BENCHMARK_CAPTURE(BM_ParseBvh, 14_07, std::string("14_07.bvh"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ParseBvh, 05_01, std::string("05_01.bvh"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ParseBvh, cmu_13_26, std::string("cmu-13_26.bvh"))->Unit(benchmark::kMillisecond);

/// The three files, `copies` times each, parsed by tbb::parallel_for (one file per task)
/// with at most state.range(0) threads. Wall-clock time: the aggregate rate.
void BM_ParseBvhParallel(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const int copies = 4;
  std::vector<const std::string*> texts;
  int64_t bytes = 0;
  for (int c = 0; c < copies; ++c) {
    for (const std::string& name : kSampleFiles) {
      texts.push_back(&sample_text(name));
      bytes += static_cast<int64_t>(texts.back()->size());
    }
  }
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  for (auto _ : state) {
    std::vector<int> frames(texts.size());
    tbb::parallel_for(std::size_t{0}, texts.size(),
                      [&](std::size_t i) { frames[i] = mv::io::parse_bvh(*texts[i], "parallel.bvh").frame_count(); });
    benchmark::DoNotOptimize(frames.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * bytes);
  state.counters["threads"] = threads;
}
BENCHMARK(BM_ParseBvhParallel)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

/// Writer throughput, in bytes of BVH text produced.
void BM_FormatBvh(benchmark::State& state, const std::string& name) {
  const mv::Motion motion = mv::io::parse_bvh(sample_text(name), name);
  std::size_t size = 0;
  for (auto _ : state) {
    const std::string text = mv::io::format_bvh(motion);
    size = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(size));
}
BENCHMARK_CAPTURE(BM_FormatBvh, 14_07, std::string("14_07.bvh"))->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
