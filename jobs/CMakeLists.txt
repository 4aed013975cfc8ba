# jobs/: stages, orchestration and the CLI.
mv_add_room(mv_jobs jobs mv_io mv_engine TBB::tbb spdlog::spdlog fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(motionvocab main.cpp)
target_link_libraries(motionvocab PRIVATE mv_jobs mv_warnings)
target_compile_definitions(mv_jobs PUBLIC MV_VERSION="${PROJECT_VERSION}")
set_target_properties(motionvocab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Distributed runs (jobs/pipeline/distributed.hpp): mpirun -np R motionvocab run CONFIG.
# Only distributed.cpp sees MPI (its C API; the C++ bindings are skipped), so switching
# the option rebuilds one file.
option(MV_WITH_MPI "Build motionvocab run with MPI (OpenMPI from Debian)" OFF)
if(MV_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  get_target_property(mv_mpi_includes MPI::MPI_C INTERFACE_INCLUDE_DIRECTORIES)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/jobs/pipeline/distributed.cpp PROPERTIES
    COMPILE_DEFINITIONS "MV_WITH_MPI;OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1" INCLUDE_DIRECTORIES "${mv_mpi_includes}")
  target_link_libraries(mv_jobs INTERFACE $<LINK_ONLY:MPI::MPI_C>)
  find_program(MV_MPIEXEC NAMES mpirun mpiexec REQUIRED)
endif()
