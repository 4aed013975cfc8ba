#pragma once
// The run's last derivation (config `global.enabled`): one vocabulary across every session
// of the archive, once all sessions are through, recorded in provenance as a pseudo-session
// "_global" whose "derive" stage's message names the geodesic methods used (its other
// stages are "n/a").

#include "io/archive/archive.hpp"
#include "io/archive/run_store.hpp"
#include "io/config/config.hpp"

namespace mv::jobs {

/// Derives /vocab/_global (skipped when current unless `force`; "stopped" when the run was
/// stopped, nothing computed). Commits on success. Bad input is a failed stage with its
/// message; archive errors propagate.
io::RunSession global_step(io::ArchiveWriter& archive, const io::Config& config, bool force, bool stopped);

}  // namespace mv::jobs
