// Running a study on a Slurm cluster: a specimen step, a job array whose task I runs
// shard I/N of the study into its own database (`rockcut run --shard I/N`), and a
// merge job that folds the shards into the campaign database (campaign/merge.h) and
// records which array tasks died, so their jobs show as failed in `rockcut status`.
//
// Everything lives in the campaign folder beside the database, on the filesystem the
// compute nodes share:
//   <db dir>/<study>-slurm/submission.json   study, shard count, every submission's job ids
//                          scripts/          prepare.sh, array.sh, merge.sh
//                          logs/             prepare-<job>.out, task-<array>_<task>.out,
//                          merge-<job>.out shard-<I>.db      array task I's database (it keeps its
//                          finished jobs) <study>/<job_id>/ the jobs' signal and plot files tasks/
//                          <array>_<task>.started, .exit: written by each task tasks-<array>.json
//                          how each task ended, written by the merge
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaign/store.h"
#include "campaign/study.h"

namespace rockcut {

// ---------------------------------------------------------------- processes

struct CommandResult {
  int status = 0;  // exit status; 128 + signal; 127 when the program was not found
  std::string out, err;
};

// Runs argv[0] (looked up on PATH) without a shell, capturing stdout and stderr.
CommandResult run_command(const std::vector<std::string>& argv);

// 'text' quoted for bash.
std::string shell_quote(const std::string& text);

// ---------------------------------------------------------------- Slurm's answers

// Task ids such as "0-3,7,9-13:2%4" (the throttle is ignored) and back, compressed.
std::vector<int> parse_task_ranges(const std::string& text);
std::string format_task_ranges(const std::vector<int>& tasks);

// One job, or one array task, as `scontrol -o show job` reports it.
struct SlurmJob {
  std::string job_id;        // JobId
  std::string array_job_id;  // ArrayJobId; empty for a plain job
  int task = -1;             // ArrayTaskId (one record per task after expanding ranges)
  std::string state;         // JobState: PENDING, RUNNING, COMPLETED, FAILED, TIMEOUT, CANCELLED...
  std::string reason, exit_code, run_time, start_time;
  bool terminal() const;  // it will not run (any more)
  bool ran() const;       // it started
  // How a rockcut array task ended: ok | jobs-failed (exit 4: the shard recorded its
  // failed jobs) | failed (died: timeout, out of memory, killed, crash) | never-ran |
  // unfinished.
  std::string outcome() const;
};

// Parses `scontrol -o show job ...` (one line per job or array-task record).
std::vector<SlurmJob> parse_scontrol_jobs(const std::string& text);

// ---------------------------------------------------------------- submitting

struct SlurmOptions {
  std::string db;                // campaign database; the folder goes beside it
  std::string exe;               // rockcut executable the jobs run (absolute)
  std::string cache_dir;         // specimen cache the jobs share (exported as ROCKCUT_CACHE_DIR)
  std::vector<std::string> set;  // --set KEY=VALUE overrides, passed on to every job
  std::string partition, time;   // sbatch --partition, --time (all jobs)
  std::vector<std::string>
      sbatch_args;  // more sbatch options for every job (--account=..., --mem=...)
  int cpus_per_task = 1;
  int shards = 0;         // array tasks; 0 = from jobs_per_task
  int jobs_per_task = 0;  // 0 = 1 (at most 1000 tasks)
  int array_max = 0;      // tasks running at once (--array=...%M); 0 = no limit
  bool prepare = true;    // a specimen step before the array
  bool retry_failed = false;
  bool write_files = true;
  bool dry_run = false;  // write the scripts, submit nothing
};

struct SlurmSubmission {
  std::string study, study_file, db, folder;
  int shards = 0;
  std::vector<int> tasks;  // array tasks submitted; empty: nothing left to run
  int jobs_side_by_side = 1, threads_per_job = 1;
  std::string prepare_job, array_job, merge_job;   // Slurm job ids; empty when not submitted
  std::vector<std::vector<std::string>> commands;  // the sbatch command lines
  std::string submitted_at;
  nlohmann::ordered_json to_json() const;
};

// Which array tasks have work left: a task whose shard holds a job that is pending or
// running, or failed because its task died (error_kind 'slurm'), or failed at all with
// retry_failed. `states` by design position (JobState::position).
std::vector<int> tasks_with_work(const std::vector<JobState>& states, int shards,
                                 bool retry_failed);

// Registers the study in the database (all jobs pending that are not there yet), writes
// the scripts into the campaign folder and submits them (unless dry_run). Resubmitting
// keeps the shard count of the first submission and submits only the tasks with work
// left; it is refused while an earlier submission's jobs are still queued.
SlurmSubmission submit_study(const Study& study, const std::string& study_file,
                             const SlurmOptions& o);

// The campaign folder of a database and study.
std::string slurm_folder(const std::string& db, const std::string& study);

// ---------------------------------------------------------------- waiting, tasks

struct SlurmWait {
  bool left_queue = false;  // false: timed out, or the job can never run
  std::string state, exit_code, reason;
  double waited_s = 0.0;
};

// Polls squeue until the job has left the queue (or timeout_s > 0 passes), then asks
// scontrol how it ended. `array_job` (may be empty) is only for the progress lines.
SlurmWait wait_for_slurm_job(const std::string& job_id, const std::string& array_job,
                             double timeout_s, double poll_s = 2.0);

// For the merge job: how the array's tasks ended, from scontrol, or, for a task it has
// forgotten (MinJobAge after the task ended), from what the task's script wrote into
// <folder>/tasks/<array>_<task>.started and .exit (a task that started and never wrote
// its exit status was killed). Writes <folder>/tasks-<array>.json and marks the
// unfinished jobs of each task that died as failed (error_kind 'slurm', the reason and
// the task's log). `tasks`: the ids submitted (empty: from submission.json). Returns
// the record.
nlohmann::ordered_json record_array_tasks(const std::string& folder, const std::string& db,
                                          const std::string& array_job,
                                          const std::vector<int>& tasks = {});

// The marking part, for the given tasks of an N-task array: every pending or running
// job of the campaign whose position % N is the task's becomes failed with its reason.
// Returns the number of jobs marked.
std::size_t mark_task_jobs_failed(const std::string& db, const std::string& campaign, int shards,
                                  const std::vector<std::pair<int, std::string>>& task_reasons);

}  // namespace rockcut
