cmake_minimum_required(VERSION 3.25)
project(motionvocab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MV_BUILD_PERF "Build the Google Benchmark kernels" ON)
option(MV_UNITY_BUILD "Compile each room's sources in batches (unity build); tests stay one file each" ON)

# Every dependency is a Debian package; nothing is downloaded.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Spectra REQUIRED PATHS /usr/share/spectra/cmake)
find_package(TBB REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED)

add_library(mv_warnings INTERFACE)
target_compile_options(mv_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)
if(MV_SANITIZE)
  # ON means address,undefined; any other value is the -fsanitize list itself ("thread").
  set(mv_sanitizers ${MV_SANITIZE})
  if(MV_SANITIZE MATCHES "^(ON|On|on|TRUE|True|true|YES|yes|1)$")
    set(mv_sanitizers address,undefined)
  endif()
  target_compile_options(mv_warnings INTERFACE -fsanitize=${mv_sanitizers} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(mv_warnings INTERFACE -fsanitize=${mv_sanitizers})
endif()
# libFuzzer targets (tests/fuzz): clang only; every room gets coverage instrumentation.
option(MV_FUZZ "Build the libFuzzer targets in tests/fuzz (clang)" OFF)
if(MV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MV_FUZZ=ON needs clang: -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  target_compile_options(mv_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(mv_warnings INTERFACE -fsanitize=address,undefined)
endif()

# One static library per room; a room links only what it may include, so the
# layering (jobs -> io -> engine) is enforced by the linker.
function(mv_add_room name dir)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.cpp)
  list(FILTER sources EXCLUDE REGEX "/main\\.cpp$")
  if(NOT sources)  # a room with headers only (or not written yet)
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARGN})
    return()
  endif()
  add_library(${name} STATIC ${sources})
  # One translation unit per batch of the room's files: CI builds the tree four times.
  set_target_properties(${name} PROPERTIES UNITY_BUILD ${MV_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 16)
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARGN} PRIVATE mv_warnings)
endfunction()

add_subdirectory(engine)
add_subdirectory(io)
add_subdirectory(jobs)
add_subdirectory(web)  # the report player's three.js bundle

if(MV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MV_BUILD_PERF)
  add_subdirectory(perf)
endif()
if(MV_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# GCC 12 with sanitizers reports -Wmaybe-uninitialized inside libstdc++'s <regex>
# (std::function in regex_automaton.h); GCC's manual warns that sanitizers raise false
# positives of exactly this warning. Only the files that include <regex> lose it, and only
# in sanitizer builds; the regular build keeps it as an error.
if(MV_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/jobs/ingest/session_grouping.cpp
    DIRECTORY jobs PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
  if(MV_BUILD_TESTS)
    set_source_files_properties(${PROJECT_SOURCE_DIR}/tests/report/report_browser_test.cpp
      DIRECTORY tests PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
  endif()
endif()
