// The campaign database (SQLite, schema in schemas/db/, migrated on open): studies,
// jobs with their parameters as columns and as canonical JSON, results per pass, lab
// results, provenance and the files each job wrote. WAL mode, one writer per database
// (a lock file held by `rockcut run`), one transaction per finished job.
#pragma once

#include <SQLiteCpp/Database.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "campaign/job.h"
#include "campaign/study.h"

namespace rockcut {

// An exclusive claim on a database for writing, released when the process ends
// however it ends (flock). A second claim is refused with who holds it.
class WriterLock {
 public:
  explicit WriterLock(const std::string& db_path);
  ~WriterLock();
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

 private:
  int fd_ = -1;
};

struct JobState {
  std::string id, status, error, error_kind, label;
  int attempts = 0;
  int position = 0;
};

class CampaignStore {
 public:
  // Opens (or creates) the database and brings its schema up to date.
  explicit CampaignStore(const std::string& path);

  int schema_version();
  static int latest_schema_version();

  // Records the study and its jobs (new ones pending); returns the campaign id.
  int register_study(const Study& study, const std::vector<double>& est_particle_steps);
  // Jobs left 'running' by a process that died are pending again (call under the lock).
  int reset_interrupted();
  std::vector<JobState> jobs_of(int campaign_id);
  std::vector<JobState> jobs_of(const std::string& study_name);

  // Also records this process's pid, so that `rockcut status` can tell if it died.
  void mark_running(const std::string& job_id, const std::string& host);
  // Results, files, provenance and status in one transaction.
  void record(const JobSpec& job, const JobOutcome& outcome, const std::string& started_at,
              const std::string& finished_at, const std::string& host);
  void mark_pending(const std::vector<std::string>& job_ids);
  // Those of the jobs still 'running' are pending again, with `reason` as their error
  // (error_kind 'interrupted'); returns how many.
  int mark_interrupted(const std::vector<std::string>& job_ids, const std::string& reason);

  SQLite::Database& db() { return db_; }
  const std::string& path() const { return path_; }

 private:
  void migrate();
  std::string path_;
  SQLite::Database db_;
  std::mutex mu_;  // one writer: calls from several job threads are serialised
};

std::string utc_now();
std::string host_name();

// Whether a job marked running by process `pid` on `host` is certainly not running any more:
// the host is this one and no such process exists. Unknown (another host, no pid): false.
bool process_is_gone(const std::string& host, long long pid);

}  // namespace rockcut
