find_package(benchmark REQUIRED)

# One benchmark executable per file: perf/bench_<name>.cpp -> bench_<name>.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE mv_jobs benchmark::benchmark mv_warnings)
  target_compile_definitions(${name} PRIVATE MV_SAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/data/sample")
endforeach()
