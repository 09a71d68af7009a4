#include "campaign/store.h"

#include <SQLiteCpp/Statement.h>
#include <SQLiteCpp/Transaction.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "campaign/job.h"
#include "campaign/schemas.h"
#include "core/base/version.h"

namespace rockcut {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

bool process_is_gone(const std::string& host, long long pid) {
  if (pid <= 0 || host != host_name()) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

WriterLock::WriterLock(const std::string& db_path) {
  const std::string lock = db_path + ".lock";
  const std::filesystem::path dir = std::filesystem::path(db_path).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error(fmt::format("{}: cannot open: {}", lock, std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char holder[256] = {};
    const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(fmt::format(
        "{} is being written by another rockcut run ({}); wait for it to finish, or use another "
        "--db",
        db_path, n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : "holder unknown"));
  }
  const std::string me = fmt::format("pid {} on {} since {}", ::getpid(), host_name(), utc_now());
  if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, me.data(), me.size(), 0) < 0) {
    // The note is only for the message above; the lock itself holds.
  }
}

WriterLock::~WriterLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

namespace {

void bind_value(SQLite::Statement& q, int i, const Params& v) {
  if (v.is_null())
    q.bind(i);
  else if (v.is_boolean())
    q.bind(i, v.get<bool>() ? 1 : 0);
  else if (v.is_number_integer())
    q.bind(i, static_cast<std::int64_t>(v.get<long long>()));
  else if (v.is_number()) {
    const double d = v.get<double>();
    if (std::isfinite(d))
      q.bind(i, d);
    else
      q.bind(i);  // NaN (no steady window, no Ac) is stored as NULL
  } else if (v.is_string())
    q.bind(i, v.get<std::string>());
  else
    q.bind(i, v.dump());
}

// INSERT of the given columns, values taken from `row` by name (missing = NULL).
void insert_row(SQLite::Database& db, const std::string& table,
                const std::vector<std::string>& cols, const Params& row,
                const std::string& conflict = "") {
  std::string names, marks;
  for (const auto& c : cols) {
    names += (names.empty() ? "" : ", ") + c;
    marks += marks.empty() ? "?" : ", ?";
  }
  SQLite::Statement q(
      db, fmt::format("INSERT INTO {} ({}) VALUES ({}) {}", table, names, marks, conflict));
  for (std::size_t i = 0; i < cols.size(); ++i)
    bind_value(q, static_cast<int>(i) + 1, row.contains(cols[i]) ? row.at(cols[i]) : Params());
  q.exec();
}

const std::vector<std::string> kJobColumns = [] {
  std::vector<std::string> cols = cut_parameter_keys();
  cols.push_back("material_key");
  for (const auto& k : lab_parameter_keys()) cols.push_back(k);
  return cols;
}();

}  // namespace

CampaignStore::CampaignStore(const std::string& path)
    : path_(path),
      db_((std::filesystem::path(path).has_parent_path()
               ? (std::filesystem::create_directories(std::filesystem::path(path).parent_path()),
                  path)
               : path),
          SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE, 10000) {
  db_.exec("PRAGMA journal_mode = WAL");
  db_.exec("PRAGMA synchronous = NORMAL");
  db_.exec("PRAGMA foreign_keys = ON");
  migrate();
}

int CampaignStore::latest_schema_version() {
  return static_cast<int>(std::size(kDatabaseMigrations));
}

int CampaignStore::schema_version() { return db_.execAndGet("PRAGMA user_version").getInt(); }

void CampaignStore::migrate() {
  const int want = latest_schema_version();
  const auto newer = [&](int have) {
    return std::runtime_error(fmt::format(
        "{}: database schema version {} is newer than this rockcut's ({}); use a newer rockcut",
        path_, have, want));
  };
  const int found = schema_version();
  if (found > want) throw newer(found);
  if (found == want) return;  // no write lock taken on an up-to-date database
  // One write transaction, the version read again inside it (another process may have
  // migrated meanwhile): a database is at a version with that version's views, or untouched.
  SQLite::Transaction t(db_, SQLite::TransactionBehavior::IMMEDIATE);
  const int have = schema_version();
  if (have > want) throw newer(have);
  if (have == want) return;
  for (int v = have; v < want; ++v) {
    db_.exec(std::string(kDatabaseMigrations[v].second));
    db_.exec(fmt::format("PRAGMA user_version = {}", v + 1));
  }
  db_.exec(std::string(kDatabaseViews));
  t.commit();
}

int CampaignStore::register_study(const Study& study, const std::vector<double>& cost) {
  std::lock_guard<std::mutex> lock(mu_);
  SQLite::Transaction t(db_);
  const std::string now = utc_now();
  {
    SQLite::Statement q(
        db_,
        "INSERT INTO campaigns (name, kind, study_file, study_json, created_at, updated_at) "
        "VALUES (?, ?, ?, ?, ?, ?) ON CONFLICT (name) DO UPDATE SET kind = excluded.kind, "
        "study_file = excluded.study_file, study_json = excluded.study_json, "
        "updated_at = excluded.updated_at");
    q.bind(1, study.name);
    q.bind(2, study.kind);
    q.bind(3, study.file);
    q.bind(4, study.source.dump());
    q.bind(5, now);
    q.bind(6, now);
    q.exec();
  }
  SQLite::Statement idq(db_, "SELECT id FROM campaigns WHERE name = ?");
  idq.bind(1, study.name);
  idq.executeStep();
  const int campaign = idq.getColumn(0).getInt();
  // The design may have changed: the campaign's job list is the study's as it is now.
  SQLite::Statement del(db_, "DELETE FROM campaign_jobs WHERE campaign_id = ?");
  del.bind(1, campaign);
  del.exec();
  for (std::size_t i = 0; i < study.jobs.size(); ++i) {
    const JobSpec& job = study.jobs[i];
    Params row = job.params;
    row["job_id"] = job.id;
    row["params_json"] = job.params.dump();
    row["pass_count"] =
        static_cast<long long>(job.params.contains("passes") ? job.params["passes"].size() : 0);
    row["est_particle_steps"] = i < cost.size() ? cost[i] : 0.0;
    std::vector<std::string> cols = {"job_id", "kind", "params_json", "pass_count",
                                     "est_particle_steps"};
    cols.insert(cols.end(), kJobColumns.begin(), kJobColumns.end());
    insert_row(db_, "jobs", cols, row, "ON CONFLICT (job_id) DO NOTHING");
    SQLite::Statement link(
        db_,
        "INSERT INTO campaign_jobs (campaign_id, job_id, position, label, levels_json) "
        "VALUES (?, ?, ?, ?, ?)");
    link.bind(1, campaign);
    link.bind(2, job.id);
    link.bind(3, static_cast<int>(i));
    link.bind(4, job.label());
    link.bind(5, job.levels.dump());
    link.exec();
  }
  t.commit();
  return campaign;
}

int CampaignStore::reset_interrupted() {
  std::lock_guard<std::mutex> lock(mu_);
  return db_.exec("UPDATE jobs SET status = 'pending' WHERE status = 'running'");
}

std::vector<JobState> CampaignStore::jobs_of(int campaign_id) {
  std::lock_guard<std::mutex> lock(mu_);
  SQLite::Statement q(
      db_,
      "SELECT j.job_id, j.status, COALESCE(j.error, ''), COALESCE(j.error_kind, ''), "
      "cj.label, j.attempts, cj.position FROM campaign_jobs cj JOIN jobs j ON "
      "j.job_id = cj.job_id WHERE cj.campaign_id = ? ORDER BY cj.position");
  q.bind(1, campaign_id);
  std::vector<JobState> out;
  while (q.executeStep())
    out.push_back({q.getColumn(0).getString(), q.getColumn(1).getString(),
                   q.getColumn(2).getString(), q.getColumn(3).getString(),
                   q.getColumn(4).getString(), q.getColumn(5).getInt(), q.getColumn(6).getInt()});
  return out;
}

std::vector<JobState> CampaignStore::jobs_of(const std::string& study_name) {
  int id = -1;
  {
    std::lock_guard<std::mutex> lock(mu_);
    SQLite::Statement q(db_, "SELECT id FROM campaigns WHERE name = ?");
    q.bind(1, study_name);
    if (q.executeStep()) id = q.getColumn(0).getInt();
  }
  return id < 0 ? std::vector<JobState>{} : jobs_of(id);
}

void CampaignStore::mark_running(const std::string& job_id, const std::string& host) {
  std::lock_guard<std::mutex> lock(mu_);
  SQLite::Statement q(db_,
                      "UPDATE jobs SET status = 'running', started_at = ?, host = ?, pid = ?, "
                      "attempts = attempts + 1 WHERE job_id = ?");
  q.bind(1, utc_now());
  q.bind(2, host);
  q.bind(3, static_cast<std::int64_t>(::getpid()));
  q.bind(4, job_id);
  q.exec();
}

int CampaignStore::mark_interrupted(const std::vector<std::string>& ids,
                                    const std::string& reason) {
  std::lock_guard<std::mutex> lock(mu_);
  SQLite::Transaction t(db_);
  int n = 0;
  for (const auto& id : ids) {
    SQLite::Statement q(db_,
                        "UPDATE jobs SET status = 'pending', error = ?, error_kind = 'interrupted' "
                        "WHERE job_id = ? AND status = 'running'");
    q.bind(1, reason);
    q.bind(2, id);
    n += q.exec();
  }
  t.commit();
  return n;
}

void CampaignStore::mark_pending(const std::vector<std::string>& ids) {
  std::lock_guard<std::mutex> lock(mu_);
  SQLite::Transaction t(db_);
  for (const auto& id : ids) {
    SQLite::Statement q(
        db_,
        "UPDATE jobs SET status = 'pending', error = NULL, error_kind = NULL WHERE job_id = ?");
    q.bind(1, id);
    q.exec();
  }
  t.commit();
}

void CampaignStore::record(const JobSpec& job, const JobOutcome& o, const std::string& started,
                           const std::string& finished, const std::string& host) {
  std::lock_guard<std::mutex> lock(mu_);
  SQLite::Transaction t(db_);
  for (const char* table : {"cut_results", "lab_results", "job_runs", "job_files"}) {
    SQLite::Statement q(db_, fmt::format("DELETE FROM {} WHERE job_id = ?", table));
    q.bind(1, job.id);
    q.exec();
  }
  const double wall = o.run.is_object() ? o.run.value("wall_s", 0.0) : 0.0;
  if (o.ok) {
    for (const Params& p : o.pass_rows) {
      Params row = p;
      row["job_id"] = job.id;
      row["pass_doc_mm"] = p.at("doc_mm");
      row["window_begin_mm"] = p.at("steady_window_mm")[0];
      row["window_end_mm"] = p.at("steady_window_mm")[1];
      row["window_found"] = p.at("steady_window_found");
      row["window_method"] = p.at("steady_window_method");
      row["result_json"] = p.dump();
      insert_row(db_, "cut_results",
                 {"job_id",
                  "pass",
                  "pass_doc_mm",
                  "offset_mm",
                  "ac_mm2",
                  "ac_nominal_mm2",
                  "ac_bookkeeping_face_mm2",
                  "ac_bookkeeping_chamfer_mm2",
                  "mean_doc_mm",
                  "e_mpa",
                  "s_mpa",
                  "m",
                  "e_nominal_mpa",
                  "s_nominal_mpa",
                  "ft_mean_n",
                  "ft_std_n",
                  "ft_max_n",
                  "fn_mean_n",
                  "fn_std_n",
                  "fn_max_n",
                  "fl_mean_n",
                  "fl_std_n",
                  "cracks_tension",
                  "cracks_shear",
                  "cracks_penetration",
                  "cracks_per_mm",
                  "window_begin_mm",
                  "window_end_mm",
                  "window_found",
                  "window_method",
                  "steps",
                  "wall_s",
                  "result_json"},
                 row);
    }
    if (!o.lab_row.is_null()) {
      Params row = o.lab_row;
      row["job_id"] = job.id;
      row["result_json"] = o.lab_row.dump();
      insert_row(db_, "lab_results",
                 {"job_id", "peak_stress_mpa", "peak_deviatoric_mpa", "strain_at_peak",
                  "young_modulus_gpa", "poisson_ratio", "behaviour", "termination",
                  "cracks_tension", "cracks_shear", "porosity", "result_json"},
                 row);
    }
    Params run = o.run;
    run["job_id"] = job.id;
    run["code_version"] = kVersion;
    run["git_commit"] = git_commit();
    run["physics_version"] = kPhysicsVersion;
    run["build_type"] = kBuildType;
    run["host"] = host;
    run["seed"] = job.params.at("seed");
    run["started_at"] = started;
    run["finished_at"] = finished;
    run["run_json"] = o.run.dump();
    insert_row(db_, "job_runs",
               {"job_id", "code_version", "git_commit", "physics_version", "build_type", "host",
                "threads", "seed", "particles", "bonds", "dt_s", "steps", "specimen_key", "wall_s",
                "started_at", "finished_at", "run_json"},
               run);
    for (const JobFile& f : o.files) {
      SQLite::Statement q(
          db_, "INSERT INTO job_files (job_id, kind, pass, path, checksum) VALUES (?, ?, ?, ?, ?)");
      q.bind(1, job.id);
      q.bind(2, f.kind);
      q.bind(3, f.pass);
      q.bind(4, f.path);
      q.bind(5, f.checksum);
      q.exec();
    }
  }
  SQLite::Statement q(db_,
                      "UPDATE jobs SET status = ?, error = ?, error_kind = ?, started_at = ?, "
                      "finished_at = ?, host = ?, wall_s = ? WHERE job_id = ?");
  q.bind(1, o.ok ? "done" : "failed");
  if (o.ok)
    q.bind(2), q.bind(3);
  else
    q.bind(2, o.error), q.bind(3, o.error_kind);
  q.bind(4, started);
  q.bind(5, finished);
  q.bind(6, host);
  if (o.ok)
    q.bind(7, wall);
  else
    q.bind(7);
  q.bind(8, job.id);
  q.exec();
  t.commit();
}

}  // namespace rockcut
