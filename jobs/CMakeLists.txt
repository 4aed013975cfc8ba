# jobs/: stages, orchestration and the CLI.
mv_add_room(mv_jobs jobs mv_io mv_engine TBB::tbb spdlog::spdlog fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(motionvocab main.cpp)
target_link_libraries(motionvocab PRIVATE mv_jobs mv_warnings)
target_compile_definitions(mv_jobs PUBLIC MV_VERSION="${PROJECT_VERSION}")
set_target_properties(motionvocab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
