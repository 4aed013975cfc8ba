#pragma once
// The regression suite's harness (perf/bench_suite.cpp, scripts/bench.sh). Three controls,
// all from the environment so one binary serves every mode:
//
//   MV_BENCH_ITERATIONS=N  every benchmark runs exactly N iterations (Google Benchmark 1.7
//                          has no "--benchmark_min_time=Nx"), so an instruction count is a
//                          function of the binary and the input alone.
//   MV_BENCH_THREADS=T     TBB may use at most T threads. Under callgrind it must be 1: the
//                          share of work each thread steals varies from run to run.
//   MV_BENCH_SLOWDOWN=F    test-only: the measured body runs round(F × iterations) extra
//                          times, spread over the run (F = 0.06 makes every kernel 1.06×
//                          as expensive). It exists so perf/check_regression_detection.sh
//                          can prove bench-compare catches a real regression; the engine
//                          is untouched.
//
// measure() is the only timed region. Under callgrind (run with --instr-atstart=no) it
// switches instrumentation on and off around the loop, so the count excludes building the
// input and Google Benchmark's own start-up.

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define MV_PERF_CALLGRIND_START() CALLGRIND_START_INSTRUMENTATION
#define MV_PERF_CALLGRIND_STOP() CALLGRIND_STOP_INSTRUMENTATION
#else
#define MV_PERF_CALLGRIND_START() ((void)0)
#define MV_PERF_CALLGRIND_STOP() ((void)0)
#endif

namespace mv::perf {

/// A positive number from the environment, or `fallback` when unset or empty.
inline double environment_number(const char* name, double fallback) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return fallback;
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(value >= 0.0)) {
    std::fprintf(stderr, "%s=%s: expected a non-negative number\n", name, text);
    std::exit(2);
  }
  return value;
}

inline double slowdown() {
  static const double f = environment_number("MV_BENCH_SLOWDOWN", 0.0);
  return f;
}

/// Benchmark::Apply hook for every suite benchmark: fixed iterations when asked.
inline void configure(benchmark::internal::Benchmark* b) {
  const double n = environment_number("MV_BENCH_ITERATIONS", 0.0);
  if (n >= 1.0) b->Iterations(static_cast<benchmark::IterationCount>(n));
}

/// Runs `body` once per iteration (plus the test-only extra passes), instrumented under
/// callgrind.
template <class Body>
void measure(benchmark::State& state, Body&& body) {
  const std::int64_t iterations = state.max_iterations;
  const std::int64_t extra = std::llround(slowdown() * static_cast<double>(iterations));
  std::int64_t i = 0;
  MV_PERF_CALLGRIND_START();
  for (auto _ : state) {
    body();
    // Extra pass after iteration i when floor((i + 1)·extra / iterations) steps up.
    if (extra > 0 && ((i + 1) * extra) / iterations > (i * extra) / iterations) body();
    ++i;
  }
  MV_PERF_CALLGRIND_STOP();
  if (extra > 0) state.counters["slowdown_passes"] = static_cast<double>(extra);
}

/// main() of a suite binary: the thread budget, then Google Benchmark as usual.
inline int run_main(int argc, char** argv) {
  std::unique_ptr<tbb::global_control> budget;
  if (const double t = environment_number("MV_BENCH_THREADS", 0.0); t >= 1.0)
    budget = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                   static_cast<std::size_t>(t));
  benchmark::AddCustomContext("mv_bench_threads",
                              std::getenv("MV_BENCH_THREADS") ? std::getenv("MV_BENCH_THREADS") : "all");
  benchmark::AddCustomContext("mv_bench_slowdown", std::to_string(slowdown()));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace mv::perf
