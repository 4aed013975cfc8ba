find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per room: tests/<dir>/*_test.cpp -> test_<room>.
# Fixtures and the bundled sample data are found through compile definitions.
function(mv_add_tests room dir)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${room} ${sources})
  target_link_libraries(test_${room} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main mv_warnings)
  target_include_directories(test_${room} PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(test_${room} PRIVATE
    MV_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    MV_SAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/data/sample"
    MV_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs"
    MV_BINARY="$<TARGET_FILE:motionvocab>"
    MV_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  gtest_discover_tests(test_${room} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${room})
endfunction()

mv_add_tests(skeleton unit/skeleton mv_engine_skeleton mv_io_motion)
mv_add_tests(segment unit/segment mv_engine_segment mv_io_config)
mv_add_tests(manifold unit/manifold mv_engine_manifold)
mv_add_tests(cluster unit/cluster mv_engine_cluster)
mv_add_tests(eval unit/eval mv_engine_eval)
mv_add_tests(vocab unit/vocab mv_engine mv_io_config mv_io_labels)
mv_add_tests(synth unit/synth mv_engine mv_io_config)
mv_add_tests(generator unit/generator mv_engine mv_io_config)
mv_add_tests(motion unit/motion mv_io_motion)
mv_add_tests(config unit/config mv_io_config)
mv_add_tests(archive unit/archive mv_io_archive)
mv_add_tests(fuzz_regressions unit/fuzz_regressions mv_io)  # inputs the fuzzers found (tests/fuzz)
mv_add_tests(integration integration mv_jobs)
add_dependencies(test_integration motionvocab)  # the tests run the real binary
# The report in headless Chromium (tests/js/check_report.mjs): its own executable, as it is slow.
mv_add_tests(report report mv_jobs)
add_dependencies(test_report motionvocab)

# The 2-rank MPI run on localhost (jobs/pipeline/distributed.hpp) against the 1-process run.
if(MV_WITH_MPI)
  add_test(NAME run_mpi_two_ranks COMMAND test_integration --gtest_filter=RunMpi.*)
  set_tests_properties(run_mpi_two_ranks PROPERTIES ENVIRONMENT "MV_MPIEXEC=${MV_MPIEXEC}" LABELS integration TIMEOUT 600)
endif()

# The quality harness on the dev set (scripts/quality.sh, docs/quality.md) under the shipped
# defaults: a floor a little under today's reading, so a change that loses meaning fails.
add_test(NAME Quality.DevSetUnderTheDefaults
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/quality.py --binary $<TARGET_FILE:motionvocab> --jobs 1
    --check --min-mean-nmi 0.80 --min-mean-ari 0.72 --min-take-nmi 0.70 -o ${CMAKE_CURRENT_BINARY_DIR}/tmp/quality.json
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Quality.DevSetUnderTheDefaults PROPERTIES LABELS integration TIMEOUT 900)

# The Python package (python/motionvocab) under pytest, on archives the binary makes; needs
# Debian's python3-pytest (scripts/setup.sh installs it).
add_test(NAME Python.ArchivePackage
  COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Python.ArchivePackage PROPERTIES LABELS integration TIMEOUT 600
  ENVIRONMENT "MV_BINARY=$<TARGET_FILE:motionvocab>;MV_TEST_TMP_DIR=${CMAKE_CURRENT_BINARY_DIR}/tmp/python;PYTHONPATH=${PROJECT_SOURCE_DIR}/python")

# ThreadSanitizer builds: a deliberate race that scripts/sanitize.sh tsan must see reported.
if(MV_SANITIZE STREQUAL "thread")
  add_executable(tsan_race_canary sanitizers/race_canary.cpp)
  target_link_libraries(tsan_race_canary PRIVATE mv_engine_parallel mv_warnings)
endif()

# Every loop goes through mv::parallel_for (engine/parallel/): a direct tbb::parallel_for
# would bring back ThreadSanitizer's false reports and hide the real ones among them.
add_test(NAME Conventions.LoopsUseMvParallelFor
  COMMAND sh -c "! grep -rnE 'tbb::parallel_(for|reduce|invoke|for_each)' engine io jobs --include=*.cpp --include=*.hpp | grep -v '^engine/parallel/'"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Conventions.LoopsUseMvParallelFor PROPERTIES LABELS conventions)
