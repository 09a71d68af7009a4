// Runs a study's jobs on this machine with oneTBB: each specimen is built once, before
// the jobs that share it; jobs run side by side, the most expensive first; every
// finished job is stored at once, so a killed campaign resumes where it stopped.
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
  std::string materials_dir;
  int shard_index = 0, shard_count = 1;  // run only jobs whose position % count == index
};

struct RunSummary {
  std::size_t planned = 0;       // jobs in the study (this shard)
  std::size_t already_done = 0;  // skipped, finished before
  std::size_t skipped_failed = 0;
  std::size_t ran = 0, succeeded = 0, failed = 0;
  std::size_t failed_total = 0;  // failed jobs of the study after this run
  int jobs = 0, threads_per_job = 0;
  double wall_s = 0.0;
};

// Default database of a study: results/<study>.db under the source tree.
std::string default_database(const Study& study);

RunSummary run_study(const Study& study, const std::string& db_path, const RunOptions& options);

}  // namespace rockcut
