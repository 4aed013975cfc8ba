find_package(benchmark REQUIRED)

# One benchmark executable per file: perf/bench_<name>.cpp -> bench_<name>.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  if(name STREQUAL "bench_suite")
    # The regression suite (scripts/bench.sh) needs only the engine and the motion and
    # config readers, so it builds even while the archive or job rooms are mid-change.
    target_link_libraries(${name} PRIVATE mv_engine mv_io_motion mv_io_config TBB::tbb benchmark::benchmark mv_warnings)
  else()
    target_link_libraries(${name} PRIVATE mv_jobs benchmark::benchmark mv_warnings)
  endif()
  target_compile_definitions(${name} PRIVATE MV_SAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/data/sample")
endforeach()

# The regression suite's comparison rule on synthetic result files (scripts/bench.sh makes
# real ones; perf/check_regression_detection.sh checks a slowed build against a normal one).
if(MV_BUILD_TESTS)
  add_test(NAME perf_bench_compare
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/bench_compare_test.sh ${PROJECT_SOURCE_DIR}/scripts/bench-compare)
  set_tests_properties(perf_bench_compare PROPERTIES LABELS perf-smoke)
endif()
