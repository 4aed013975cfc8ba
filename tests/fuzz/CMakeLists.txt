# libFuzzer targets (MV_FUZZ=ON, clang only): the BVH reader, the config loader and the
# archive opener. The project's code is built with coverage instrumentation and
# ASan+UBSan (top-level CMakeLists); each target links libFuzzer's main.
# scripts/fuzz.sh builds and runs them.

function(mv_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} mv_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

mv_add_fuzzer(bvh_fuzz mv_io_motion)
mv_add_fuzzer(config_fuzz mv_io_config)
mv_add_fuzzer(archive_fuzz mv_io_archive)
