#pragma once
// `mpirun -np R motionvocab run CONFIG` (built with MV_WITH_MPI=ON): the config's sessions
// are partitioned across ranks by frame count (partition.hpp); each rank runs the pipeline
// on its share into its own part archive `<output>/parts/rank-<r>-of-<R>.h5` (serial HDF5:
// one writer per file, no parallel-HDF5 build needed, and a rank that dies loses only its
// part); rank 0 then copies every session's groups from the parts into `<output>/archive.h5`
// in input order and records one run covering all ranks. Results equal a single-process
// run's: each session is computed the same way wherever it runs.

#include "jobs/pipeline/pipeline.hpp"

namespace mv::jobs {

/// True when this process was started by an MPI launcher with more than one rank (and the
/// build has MPI).
bool launched_as_mpi_job();

/// The distributed run. Call instead of run_pipeline when launched_as_mpi_job(). Every rank
/// returns the same counts (inputs rejected, sessions failed, stopped); only rank 0's
/// `record` holds the merged run, and `is_root` says which one this is.
PipelineResult run_pipeline_distributed(const io::Config& config, const PipelineOptions& options, bool& is_root);

}  // namespace mv::jobs
