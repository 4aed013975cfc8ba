// AMC text parsing throughput on the real take 86_01.amc (3.6 MB, 4579 frames x 62
// channels): the step that dominated the prototype's per-trial time.

#include <benchmark/benchmark.h>

#include <string>

#include "io/motion/asf_amc.hpp"
#include "io/motion/motion_file.hpp"

namespace {

const std::string kSample = MV_SAMPLE_DATA_DIR;

void BM_ParseAmc(benchmark::State& state) {
  const mv::Skeleton skeleton = mv::io::read_asf(kSample + "/86.asf");
  const std::string text = mv::io::read_file_bytes(kSample + "/86_01.amc");
  for (auto _ : state) {
    mv::Motion motion = mv::io::parse_amc(text, skeleton, 120.0, "86_01.amc");
    benchmark::DoNotOptimize(motion.frames.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(text.size()));
  state.counters["frames"] = 4579;
}
BENCHMARK(BM_ParseAmc)->Unit(benchmark::kMillisecond);

void BM_ParseAsf(benchmark::State& state) {
  const std::string text = mv::io::read_file_bytes(kSample + "/86.asf");
  for (auto _ : state) {
    mv::Skeleton skeleton = mv::io::parse_asf(text, "86.asf");
    benchmark::DoNotOptimize(skeleton.joints.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(text.size()));
}
BENCHMARK(BM_ParseAsf)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
