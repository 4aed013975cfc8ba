#include "jobs/pipeline/distributed.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "io/archive/archive_layout.hpp"
#include "io/motion/motion_file.hpp"
#include "jobs/ingest/session_grouping.hpp"
#include "jobs/pipeline/global_step.hpp"
#include "jobs/pipeline/partition.hpp"

#if defined(MV_WITH_MPI)
#include <mpi.h>
#endif

namespace mv::jobs {

namespace fs = std::filesystem;

bool launched_as_mpi_job() {
#if defined(MV_WITH_MPI)
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    if (const char* value = std::getenv(variable); value != nullptr && std::atoi(value) > 1) return true;
  }
#endif
  return false;
}

#if !defined(MV_WITH_MPI)

PipelineResult run_pipeline_distributed(const io::Config&, const PipelineOptions&, bool&) {
  throw std::logic_error("this motionvocab was built without MPI (configure with -DMV_WITH_MPI=ON)");
}

#else

namespace {

/// MPI_Init/MPI_Finalize for the duration of the run.
struct MpiSession {
  MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  ~MpiSession() { MPI_Finalize(); }
  int rank = 0;
  int size = 1;
};

std::string part_path(const io::Config& config, int rank, int ranks) {
  return (fs::path(config.output) / "parts" / ("rank-" + std::to_string(rank) + "-of-" + std::to_string(ranks) + ".h5"))
      .string();
}

/// Copies each session's groups from the parts into the run archive, in input order, and
/// records the merged run.
io::RunRecord merge_parts(const io::Config& config, const PipelineOptions& options, const std::vector<int>& rank_of,
                          int ranks, const io::RunRecord& own, bool stopped) {
  io::ArchiveWriter archive(run_archive_path(config), options.tool_version);
  std::vector<io::RunRecord> parts;
  std::vector<std::unique_ptr<io::ArchiveReader> > readers;
  for (int r = 0; r < ranks; ++r) {
    readers.push_back(std::make_unique<io::ArchiveReader>(part_path(config, r, ranks)));
    const std::vector<io::RunRecord> runs = io::read_run_records(*readers.back());
    if (runs.empty()) throw io::ArchiveError(part_path(config, r, ranks) + ": no run recorded");
    parts.push_back(runs.back());
  }
  io::RunRecord merged = own;
  merged.ranks = ranks;
  merged.sessions.clear();
  merged.input_files.clear();
  merged.input_sha256.clear();
  merged.rejections.clear();
  merged.wall_s = 0.0;
  std::vector<std::size_t> next(static_cast<std::size_t>(ranks), 0);
  for (const int r : rank_of) {
    const io::RunRecord& part = parts[static_cast<std::size_t>(r)];
    const io::RunSession& session = part.sessions.at(next[static_cast<std::size_t>(r)]++);
    merged.sessions.push_back(session);
    const io::ArchiveReader& reader = *readers[static_cast<std::size_t>(r)];
    for (const std::string& object :
         {io::layout::session_path(session.session), io::layout::vocab_path(session.session)}) {
      if (reader.exists(object)) archive.copy_object_from(reader, object);
    }
  }
  for (const io::RunRecord& part : parts) {
    merged.input_files.insert(merged.input_files.end(), part.input_files.begin(), part.input_files.end());
    merged.input_sha256.insert(merged.input_sha256.end(), part.input_sha256.begin(), part.input_sha256.end());
    merged.rejections.insert(merged.rejections.end(), part.rejections.begin(), part.rejections.end());
    merged.wall_s = std::max(merged.wall_s, part.wall_s);
    if (part.status != "complete") merged.status = part.status;
  }
  if (config.global.enabled) {
    archive.commit();  // the sessions first: a failed global derivation keeps them
    merged.sessions.push_back(global_step(archive, config, options.force, stopped));
  }
  io::write_run_record(archive, merged);
  archive.commit();
  return merged;
}

}  // namespace

PipelineResult run_pipeline_distributed(const io::Config& config, const PipelineOptions& options, bool& is_root) {
  MpiSession mpi;
  is_root = mpi.rank == 0;
  // Every rank groups the inputs and probes frame counts itself: same inputs, same plan.
  const GroupedInputs grouped = group_inputs(config.ingest);
  std::vector<std::int64_t> frames;
  for (const SessionInputs& s : grouped.sessions) {
    std::int64_t total = 0;
    for (const std::string& f : s.files) total += io::probe_frame_count(f);
    frames.push_back(total);
  }
  const std::vector<int> rank_of = assign_sessions_to_ranks(frames, mpi.size);
  PipelineOptions own = options;
  own.archive_path = part_path(config, mpi.rank, mpi.size);
  own.take_session.assign(rank_of.size(), false);
  std::int64_t own_frames = 0;
  for (std::size_t i = 0; i < rank_of.size(); ++i) {
    own.take_session[i] = rank_of[i] == mpi.rank;
    if (own.take_session[i]) own_frames += frames[i];
  }
  own.report = nullptr;
  own.global = false;
  spdlog::info("rank {}/{}: {} of {} sessions, {} frames", mpi.rank, mpi.size,
               std::count(rank_of.begin(), rank_of.end(), mpi.rank), rank_of.size(), own_frames);

  PipelineResult result;
  int failed_here = 0;
  try {
    result = run_pipeline(config, own);
  } catch (const std::exception& e) {
    spdlog::critical("rank {}: {}", mpi.rank, e.what());
    failed_here = 1;
  }
  // Counts every rank reports the same; a rank that failed outright stops the merge.
  int local[4] = {result.inputs_rejected, result.sessions_failed, result.stopped ? 1 : 0, failed_here};
  int total[4] = {0, 0, 0, 0};
  MPI_Allreduce(local, total, 4, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  if (total[3] > 0)
    throw std::runtime_error(std::to_string(total[3]) + " rank(s) failed; their part archives are kept for a rerun");
  result.inputs_rejected = total[0];
  result.sessions_failed = total[1];
  result.stopped = total[2] > 0;
  result.archive_path = run_archive_path(config);
  if (is_root) {
    result.record = merge_parts(config, options, rank_of, mpi.size, result.record, result.stopped);
    if (options.report && !result.stopped) result.report_error = options.report(result.archive_path, config.output);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return result;
}

#endif

}  // namespace mv::jobs
