// Runs a study's jobs on this machine with oneTBB: each specimen is built once, before
// the jobs that share it; jobs run side by side, the most expensive first; every
// finished job is stored at once, so a killed campaign resumes where it stopped. SIGTERM
// and SIGINT stop it cleanly: running jobs go back to pending (campaign/interrupt.h).
#pragma once

#include <cstddef>
#include <string>

#include "campaign/study.h"

namespace rockcut {

struct RunOptions {
  int jobs = 0;             // jobs side by side; 0 = min(cores, jobs to run)
  int threads_per_job = 0;  // threads inside a job; 0 = cores / jobs
  bool retry_failed = false;
  bool force = false;       // rerun finished jobs too
  bool quiet = false;       // no progress lines
  bool write_files = true;  // signals, curves and plots per job
  bool snapshots = false;   // and VTK snapshots at the end of each pass (needs write_files)
  std::string files_dir;    // default: beside the database, <db dir>/<study>/
  std::string cache_dir;    // specimens; empty = default
  int shard_index = 0, shard_count = 1;  // run only jobs whose position % count == index
  std::string resume_command;  // told when a signal stops the run; default "rockcut run <study>"
};

struct RunSummary {
  std::size_t planned = 0;       // jobs in the study (this shard)
  std::size_t already_done = 0;  // skipped, finished before
  std::size_t skipped_failed = 0;
  std::size_t ran = 0, succeeded = 0, failed = 0;
  std::size_t failed_total = 0;  // failed jobs of the study after this run
  int jobs = 0, threads_per_job = 0;
  double wall_s = 0.0;
  int stopped_by = 0;           // the signal that stopped the run, or 0
  std::size_t interrupted = 0;  // running jobs it put back to pending
  // Replicates chosen from the scatter (campaign/replicates.h): the rounds run, and the
  // points that reached their max short of the precision.
  int rounds = 1;
  std::size_t points_at_max = 0;
};

// How long running jobs get to notice a stop signal before the runner puts them back to
// pending itself and leaves at once (_exit(128 + signal)): $ROCKCUT_STOP_GRACE_S, else 5 s.
// Slurm sends SIGKILL KillWait seconds (default 30) after SIGTERM.
double stop_grace_seconds();

// Default database of a study: results/<study>.db under the source tree.
std::string default_database(const Study& study);

RunSummary run_study(const Study& study, const std::string& db_path, const RunOptions& options);

}  // namespace rockcut
