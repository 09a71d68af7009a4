#include "campaign/slurm.h"

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <SQLiteCpp/Transaction.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core/io/file_publish.h"

extern char** environ;

namespace rockcut {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- processes

CommandResult run_command(const std::vector<std::string>& argv) {
  if (argv.empty()) throw std::invalid_argument("run_command: no program");
  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0)
    throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
  if (::pipe2(err, O_CLOEXEC) != 0) {
    ::close(out[0]), ::close(out[1]);
    throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err[1], 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(out[1]);
  ::close(err[1]);
  CommandResult r;
  if (rc != 0) {
    ::close(out[0]);
    ::close(err[0]);
    r.status = rc == ENOENT ? 127 : 126;
    r.err = fmt::format("{}: {}", argv[0], rc == ENOENT ? "command not found" : std::strerror(rc));
    return r;
  }
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(status)     ? WEXITSTATUS(status)
             : WIFSIGNALED(status) ? 128 + WTERMSIG(status)
                                   : 1;
  return r;
}

std::string shell_quote(const std::string& s) {
  if (!s.empty() &&
      s.find_first_not_of(
          "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./=:,+%@-") ==
          std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string command_line(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) {
    if (!s.empty()) s += ' ';
    s += shell_quote(a);
  }
  return s;
}

// What a Slurm step left behind (a mark it may not have written yet reads as empty).
std::string read_text(const std::string& path) {
  return fs::exists(path) ? read_text_file(path) : std::string();
}

void write_text(const std::string& path, const std::string& text, bool executable = false) {
  write_text_file(path, text, "rockcut slurm", executable);
}

}  // namespace

// ---------------------------------------------------------------- Slurm's answers

std::vector<int> parse_task_ranges(const std::string& text) {
  std::string s = text.substr(0, text.find('%'));
  std::set<int> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, ',');) {
    part = trim(part);
    if (part.empty()) continue;
    int step = 1;
    if (const auto colon = part.find(':'); colon != std::string::npos) {
      step = std::max(1, std::stoi(part.substr(colon + 1)));
      part = part.substr(0, colon);
    }
    const auto dash = part.find('-');
    const int lo = std::stoi(part.substr(0, dash));
    const int hi = dash == std::string::npos ? lo : std::stoi(part.substr(dash + 1));
    for (int i = lo; i <= hi; i += step) out.insert(i);
  }
  return {out.begin(), out.end()};
}

std::string format_task_ranges(const std::vector<int>& tasks) {
  std::vector<int> t = tasks;
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  std::string s;
  for (std::size_t i = 0; i < t.size();) {
    std::size_t j = i;
    while (j + 1 < t.size() && t[j + 1] == t[j] + 1) ++j;
    if (!s.empty()) s += ',';
    s += j == i ? std::to_string(t[i]) : fmt::format("{}-{}", t[i], t[j]);
    i = j + 1;
  }
  return s;
}

namespace {

const std::set<std::string>& unfinished_states() {
  static const std::set<std::string> s = {
      "PENDING",   "RUNNING",       "CONFIGURING", "COMPLETING",  "SUSPENDED",
      "REQUEUED",  "REQUEUE_HOLD",  "REQUEUE_FED", "RESIZING",    "SIGNALING",
      "STAGE_OUT", "RESV_DEL_HOLD", "STOPPED",     "SPECIAL_EXIT"};
  return s;
}

}  // namespace

bool SlurmJob::terminal() const { return !state.empty() && !unfinished_states().count(state); }

bool SlurmJob::ran() const {
  if (state == "PENDING") return false;
  if (!run_time.empty() && run_time != "00:00:00" && run_time != "0:00") return true;
  return state == "COMPLETED" || state == "FAILED" || state == "TIMEOUT" ||
         state == "OUT_OF_MEMORY" || state == "NODE_FAIL" || state == "PREEMPTED" ||
         state == "RUNNING" || state == "COMPLETING";
}

std::string SlurmJob::outcome() const {
  if (!terminal()) return "unfinished";
  if (state == "COMPLETED") return "ok";
  if (state == "FAILED" && exit_code.rfind("4:0", 0) == 0) return "jobs-failed";
  if (!ran()) return "never-ran";
  return "failed";
}

std::vector<SlurmJob> parse_scontrol_jobs(const std::string& text) {
  std::vector<SlurmJob> out;
  std::stringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    line = trim(line);
    if (line.find("JobId=") == std::string::npos) continue;
    // KEY=VALUE fields separated by spaces; a word without '=' continues the last value.
    std::map<std::string, std::string> kv;
    std::string last;
    std::stringstream words(line);
    for (std::string w; words >> w;) {
      const auto eq = w.find('=');
      const bool key = eq != std::string::npos && eq > 0 &&
                       std::all_of(w.begin(), w.begin() + static_cast<long>(eq), [](char c) {
                         return std::isalnum(static_cast<unsigned char>(c)) || c == ':' || c == '/';
                       });
      if (key) {
        last = w.substr(0, eq);
        kv[last] = w.substr(eq + 1);
      } else if (!last.empty()) {
        kv[last] += " " + w;
      }
    }
    SlurmJob j;
    j.job_id = kv["JobId"];
    j.array_job_id = kv.count("ArrayJobId") ? kv["ArrayJobId"] : "";
    j.state = kv["JobState"];
    j.reason = kv["Reason"];
    j.exit_code = kv["ExitCode"];
    j.run_time = kv["RunTime"];
    j.start_time = kv["StartTime"];
    const std::string tasks = kv.count("ArrayTaskId") ? kv["ArrayTaskId"] : "";
    if (tasks.empty() || j.array_job_id.empty()) {
      out.push_back(j);
      continue;
    }
    std::vector<int> ids;
    try {
      ids = parse_task_ranges(tasks);
    } catch (const std::exception&) {
      continue;  // not something this parser knows; skip the record
    }
    for (int t : ids) {
      SlurmJob one = j;
      one.task = t;
      if (ids.size() > 1)
        one.job_id = fmt::format("{}_{}", j.array_job_id, t);  // not split off yet
      out.push_back(one);
    }
  }
  return out;
}

// ---------------------------------------------------------------- submitting

std::string slurm_folder(const std::string& db, const std::string& study) {
  const fs::path p = fs::absolute(db);
  return (p.parent_path() / (study + "-slurm")).string();
}

nlohmann::ordered_json SlurmSubmission::to_json() const {
  nlohmann::ordered_json j;
  j["study"] = study;
  j["database"] = db;
  j["folder"] = folder;
  j["shards"] = shards;
  j["tasks"] = format_task_ranges(tasks);
  j["task_count"] = tasks.size();
  j["jobs_side_by_side"] = jobs_side_by_side;
  j["threads_per_job"] = threads_per_job;
  j["prepare_job"] = prepare_job;
  j["array_job"] = array_job;
  j["merge_job"] = merge_job;
  j["submitted_at"] = submitted_at;
  nlohmann::ordered_json cmds = nlohmann::ordered_json::array();
  for (const auto& c : commands) cmds.push_back(command_line(c));
  j["commands"] = cmds;
  return j;
}

std::vector<int> tasks_with_work(const std::vector<JobState>& states, int shards,
                                 bool retry_failed) {
  if (shards < 1) throw std::invalid_argument("tasks_with_work: shards must be >= 1");
  std::set<int> t;
  for (const JobState& s : states) {
    const bool work = s.status == "pending" || s.status == "running" ||
                      (s.status == "failed" && (retry_failed || s.error_kind == "slurm"));
    if (work) t.insert(s.position % shards);
  }
  return {t.begin(), t.end()};
}

namespace {

// The job states the database holds for the study's jobs, by design position (jobs
// it does not hold are pending).
std::vector<JobState> states_of(const Study& study, const std::string& db) {
  std::map<std::string, std::pair<std::string, std::string>> known;
  if (fs::exists(db)) {
    SQLite::Database d(db, SQLite::OPEN_READONLY, 10000);
    if (d.tableExists("jobs")) {
      SQLite::Statement q(d, "SELECT job_id, status, COALESCE(error_kind, '') FROM jobs");
      while (q.executeStep())
        known[q.getColumn(0).getString()] = {q.getColumn(1).getString(),
                                             q.getColumn(2).getString()};
    }
  }
  std::vector<JobState> out;
  for (std::size_t i = 0; i < study.jobs.size(); ++i) {
    JobState s;
    s.id = study.jobs[i].id;
    s.position = static_cast<int>(i);
    s.status = "pending";
    if (const auto it = known.find(s.id); it != known.end()) {
      s.status = it->second.first;
      s.error_kind = it->second.second;
    }
    out.push_back(s);
  }
  return out;
}

void register_in(const Study& study, const std::string& db) {
  std::vector<double> cost(study.jobs.size(), 0.0);
  for (std::size_t i = 0; i < study.jobs.size(); ++i)
    cost[i] = study.jobs[i].estimate.particle_steps;
  WriterLock lock(db);
  CampaignStore store(db);
  store.register_study(study, cost);
}

std::vector<std::string> queued_jobs(const std::vector<std::string>& ids) {
  std::vector<std::string> out;
  if (ids.empty()) return out;
  std::string list;
  for (const auto& i : ids) list += (list.empty() ? "" : ",") + i;
  const CommandResult r = run_command({"squeue", "-h", "-j", list, "-o", "%i"});
  if (r.status != 0) {
    if (r.err.find("Invalid job id") == std::string::npos)
      spdlog::warn("squeue failed ({}): {}", r.status, trim(r.err));
    return out;
  }
  std::stringstream ss(r.out);
  for (std::string l; std::getline(ss, l);)
    if (!trim(l).empty()) out.push_back(trim(l));
  return out;
}

std::string sbatch(const std::vector<std::string>& argv) {
  const CommandResult r = run_command(argv);
  if (r.status == 127)
    throw std::runtime_error(
        "sbatch: not found on PATH; `rockcut submit --slurm` runs where Slurm's "
        "commands are (a login node), or use --dry-run to only write the scripts");
  if (r.status != 0)
    throw std::runtime_error(fmt::format("sbatch failed (exit status {}): {}\n  command: {}",
                                         r.status, trim(r.err), command_line(argv)));
  std::string id = trim(r.out);
  id = id.substr(0, id.find(';'));  // "id;cluster"
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error(fmt::format("sbatch printed '{}', not a job id\n  command: {}",
                                         trim(r.out), command_line(argv)));
  return id;
}

std::string script_head(const std::string& what, const SlurmOptions& o) {
  std::string s = "#!/bin/bash\n# " + what + "\n# Written by `rockcut submit --slurm` at " +
                  utc_now() + "; it writes these again on every submission.\nset -u\n";
  s += "export ROCKCUT_CACHE_DIR=" + shell_quote(o.cache_dir) + "\n";
  return s;
}

std::string set_args(const SlurmOptions& o) {
  std::string s;
  for (const auto& kv : o.set) s += " --set " + shell_quote(kv);
  return s;
}

}  // namespace

namespace {

void check_submit_options(const Study& study, const SlurmOptions& o) {
  if (study.jobs.empty()) throw std::invalid_argument(study.name + ": the study has no jobs");
  if (o.exe.empty()) throw std::invalid_argument("submit: no rockcut executable");
  if (o.cpus_per_task < 1) throw std::invalid_argument("--cpus-per-task must be at least 1");
  if (o.shards < 0 || o.jobs_per_task < 0 || o.array_max < 0)
    throw std::invalid_argument("--shards, --jobs-per-task and --array-max must not be negative");
}

// The campaign's submission record (submission.json), empty before the first submission.
nlohmann::ordered_json read_submission_record(const std::string& record_path) {
  nlohmann::ordered_json record;
  if (fs::exists(record_path)) {
    try {
      record = nlohmann::ordered_json::parse(read_text(record_path));
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("{}: {}", record_path, e.what()));
    }
  }
  return record;
}

// The shard count, and the jobs side by side and threads of a task.
void choose_shards(const Study& study, const SlurmOptions& o, const nlohmann::ordered_json& record,
                   const std::string& record_path, SlurmSubmission& sub) {
  // The shard count is the campaign's for good: shard I keeps the jobs it finished.
  const int total = static_cast<int>(study.jobs.size());
  int wanted = 0;
  if (o.shards > 0)
    wanted = std::min(o.shards, total);
  else if (o.jobs_per_task > 0)
    wanted = (total + o.jobs_per_task - 1) / o.jobs_per_task;
  if (record.contains("shards")) {
    sub.shards = record["shards"].get<int>();
    if (wanted > 0 && wanted != sub.shards)
      throw std::invalid_argument(
          fmt::format("{} was submitted as {} shard(s) ({}); another count would run finished jobs "
                      "again. Leave "
                      "--shards/--jobs-per-task out, or use another --db",
                      study.name, sub.shards, record_path));
  } else {
    const int per = std::max(1, (total + 999) / 1000);
    sub.shards = wanted > 0 ? wanted : (total + per - 1) / per;
  }
  const int per_task = (total + sub.shards - 1) / sub.shards;
  sub.jobs_side_by_side = std::max(1, std::min(o.cpus_per_task, per_task));
  sub.threads_per_job = std::max(1, o.cpus_per_task / sub.jobs_side_by_side);
}

// An earlier submission still in the queue would write the same shard databases.
void refuse_while_queued(const Study& study, const SlurmOptions& o,
                         const nlohmann::ordered_json& record, const SlurmSubmission& sub) {
  if (!o.dry_run && record.contains("submissions") && !record["submissions"].empty()) {
    const auto& last = record["submissions"].back();
    std::vector<std::string> ids;
    for (const char* k : {"prepare_job", "array_job", "merge_job"})
      if (last.contains(k) && !last[k].get<std::string>().empty())
        ids.push_back(last[k].get<std::string>());
    const std::vector<std::string> queued = queued_jobs(ids);
    if (!queued.empty()) {
      std::string list;
      for (const auto& q : queued) list += (list.empty() ? "" : ", ") + q;
      throw std::runtime_error(
          fmt::format("the last submission of {} is still queued (Slurm job(s) {}); wait for it "
                      "(rockcut status {}), "
                      "or scancel it first",
                      study.name, list, sub.db));
    }
  }
}

struct SlurmScripts {
  std::string prepare, array, merge;
};

// The three scripts in the campaign folder: specimens, the array of shards, the merge.
SlurmScripts write_slurm_scripts(const Study& study, const SlurmOptions& o,
                                 const SlurmSubmission& sub) {
  const std::string exe = shell_quote(o.exe), study_q = shell_quote(sub.study_file);
  const std::string prepare_sh = sub.folder + "/scripts/prepare.sh";
  const std::string array_sh = sub.folder + "/scripts/array.sh";
  const std::string merge_sh = sub.folder + "/scripts/merge.sh";
  write_text(
      prepare_sh,
      script_head("rockcut: build the specimens the study's jobs need, into the shared cache.", o) +
          fmt::format("exec {} prepare {} --threads {}{}\n", exe, study_q, o.cpus_per_task,
                      set_args(o)),
      true);
  write_text(
      array_sh,
      script_head(
          fmt::format("rockcut: array task I runs shard I/{} of study {} into shard-I.db; exit "
                      "status 4 means some of its jobs failed (recorded in its database).",
                      sub.shards, study.name),
          o) +
          "i=${SLURM_ARRAY_TASK_ID:?this script runs as a Slurm array task}\n"
          "# The merge job reads these if scontrol has forgotten the task by then.\n" +
          fmt::format("mark={}\"${{SLURM_ARRAY_JOB_ID:-0}}_$i\"\n",
                      shell_quote(sub.folder + "/tasks/")) +
          "echo \"$(date -u +%Y-%m-%dT%H:%M:%SZ) on $(hostname) as job ${SLURM_JOB_ID:-?}\" > "
          "\"$mark.started\"\n" +
          fmt::format("{} run {} --db {}\"$i\".db --shard \"$i\"/{} --quiet --jobs {} "
                      "--threads-per-job {}{}{}{}\n",
                      exe, study_q, shell_quote(sub.folder + "/shard-"), sub.shards,
                      sub.jobs_side_by_side, sub.threads_per_job,
                      o.retry_failed ? " --retry-failed" : "", o.write_files ? "" : " --no-files",
                      set_args(o)) +
          "status=$?\n"
          "echo \"$status $(date -u +%Y-%m-%dT%H:%M:%SZ)\" > \"$mark.exit\"\n"
          "exit \"$status\"\n",
      true);
  write_text(
      merge_sh,
      script_head("rockcut: merge the shard databases into the campaign database; $1 is the "
                  "array's job id, "
                  "$2 its task ids.",
                  o) +
          fmt::format(
              "exec {} merge --into {} --slurm-dir {} --slurm-array \"${{1:?array job id}}\" "
              "--slurm-tasks \"${{2:?array task ids}}\"\n",
              exe, shell_quote(sub.db), shell_quote(sub.folder)),
      true);
  return {prepare_sh, array_sh, merge_sh};
}

// sbatch for the specimens (with --prepare), the array and the merge, each depending on
// the one before; a failure cancels what was submitted.
void submit_scripts(const Study& study, const SlurmOptions& o, const SlurmScripts& scripts,
                    SlurmSubmission& sub) {
  auto common = [&](const std::string& name, const std::string& log) {
    std::vector<std::string> a = {"sbatch", "--parsable", "--job-name=" + name,
                                  "--output=" + sub.folder + "/logs/" + log,
                                  "--chdir=" + sub.folder};
    if (!o.partition.empty()) a.push_back("--partition=" + o.partition);
    if (!o.time.empty()) a.push_back("--time=" + o.time);
    return a;
  };
  auto finish = [&](std::vector<std::string> a, const std::vector<std::string>& tail) {
    a.insert(a.end(), o.sbatch_args.begin(), o.sbatch_args.end());
    a.insert(a.end(), tail.begin(), tail.end());
    return a;
  };
  const std::string base = "rockcut-" + study.name;
  std::string array_spec = format_task_ranges(sub.tasks);
  if (o.array_max > 0) array_spec += fmt::format("%{}", o.array_max);

  std::vector<std::string> submitted;
  auto cancel_submitted = [&] {
    if (submitted.empty()) return;
    std::vector<std::string> c = {"scancel"};
    c.insert(c.end(), submitted.begin(), submitted.end());
    run_command(c);
  };
  try {
    if (o.prepare) {
      auto a = common(base + "-prepare", "prepare-%j.out");
      a.push_back(fmt::format("--cpus-per-task={}", o.cpus_per_task));
      a = finish(a, {scripts.prepare});
      sub.commands.push_back(a);
      if (!o.dry_run) submitted.push_back(sub.prepare_job = sbatch(a));
    }
    {
      auto a = common(base, "task-%A_%a.out");
      a.push_back("--array=" + array_spec);
      a.push_back(fmt::format("--cpus-per-task={}", o.cpus_per_task));
      // afterany: if the specimen step fails, each task builds (or fails on) its specimens itself.
      if (o.prepare)
        a.push_back("--dependency=afterany:" +
                    (o.dry_run ? std::string("PREPARE_JOB") : sub.prepare_job));
      a = finish(a, {scripts.array});
      sub.commands.push_back(a);
      if (!o.dry_run) submitted.push_back(sub.array_job = sbatch(a));
    }
    {
      const std::string array = o.dry_run ? std::string("ARRAY_JOB") : sub.array_job;
      auto a = common(base + "-merge", "merge-%j.out");
      a.push_back("--cpus-per-task=1");
      a.push_back("--dependency=afterany:" + array);
      a = finish(a, {scripts.merge, array, format_task_ranges(sub.tasks)});
      sub.commands.push_back(a);
      if (!o.dry_run) submitted.push_back(sub.merge_job = sbatch(a));
    }
  } catch (...) {
    cancel_submitted();
    throw;
  }
}

// This submission's entry in the record's history.
nlohmann::ordered_json submission_entry(const SlurmOptions& o, const SlurmSubmission& sub) {
  nlohmann::ordered_json h;
  h["submitted_at"] = sub.submitted_at;
  h["tasks"] = format_task_ranges(sub.tasks);
  h["retry_failed"] = o.retry_failed;
  h["prepare_job"] = sub.prepare_job;
  h["array_job"] = sub.array_job;
  h["merge_job"] = sub.merge_job;
  nlohmann::ordered_json cmds = nlohmann::ordered_json::array();
  for (const auto& c : sub.commands) cmds.push_back(command_line(c));
  h["commands"] = cmds;
  return h;
}

}  // namespace

SlurmSubmission submit_study(const Study& study, const std::string& study_file,
                             const SlurmOptions& o) {
  check_submit_options(study, o);
  SlurmSubmission sub;
  sub.study = study.name;
  sub.study_file = fs::absolute(study_file).lexically_normal().string();
  sub.db = fs::absolute(o.db).lexically_normal().string();
  sub.folder = slurm_folder(sub.db, study.name);
  const std::string record_path = sub.folder + "/submission.json";
  nlohmann::ordered_json record = read_submission_record(record_path);

  choose_shards(study, o, record, record_path, sub);

  if (!o.dry_run && run_command({"sbatch", "--version"}).status == 127)
    throw std::runtime_error(
        "sbatch: not found on PATH; `rockcut submit --slurm` runs where Slurm's "
        "commands are (a login node), or use --dry-run to only write the scripts");

  refuse_while_queued(study, o, record, sub);

  sub.tasks = tasks_with_work(states_of(study, sub.db), sub.shards, o.retry_failed);
  if (!o.dry_run) register_in(study, sub.db);

  fs::create_directories(sub.folder + "/scripts");
  fs::create_directories(sub.folder + "/logs");
  fs::create_directories(sub.folder + "/tasks");
  record["study"] = study.name;
  record["study_file"] = sub.study_file;
  record["database"] = sub.db;
  record["folder"] = sub.folder;
  record["shards"] = sub.shards;
  record["cache_dir"] = o.cache_dir;
  if (!record.contains("submissions")) record["submissions"] = nlohmann::ordered_json::array();
  if (!o.dry_run) write_text(record_path, record.dump(2) + "\n");  // the merge job reads it

  const SlurmScripts scripts = write_slurm_scripts(study, o, sub);
  sub.submitted_at = utc_now();
  if (sub.tasks.empty()) return sub;  // every job is finished (or failed, without --retry-failed)

  submit_scripts(study, o, scripts, sub);
  if (o.dry_run) return sub;

  nlohmann::ordered_json h = submission_entry(o, sub);
  record["submissions"].push_back(h);
  write_text(record_path, record.dump(2) + "\n");
  return sub;
}

// ---------------------------------------------------------------- waiting, tasks

SlurmWait wait_for_slurm_job(const std::string& job_id, const std::string& array_job,
                             double timeout_s, double poll_s) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  SlurmWait w;
  std::string last_note;
  int failures = 0;
  for (;;) {
    const CommandResult r = run_command({"squeue", "-h", "-j", job_id, "-o", "%T %r"});
    if (r.status == 0 && trim(r.out).empty()) break;
    if (r.status != 0 && r.err.find("Invalid job id") != std::string::npos)
      break;  // purged: long gone
    if (r.status != 0) {
      if (++failures % 30 == 1) spdlog::warn("squeue failed ({}): {}", r.status, trim(r.err));
    } else {
      std::stringstream ss(trim(r.out));
      ss >> w.state >> w.reason;
      if (w.reason == "DependencyNeverSatisfied") {
        w.waited_s = elapsed();
        return w;
      }
      std::string note =
          fmt::format("job {} {}{}", job_id, w.state,
                      w.reason.empty() || w.reason == "None" ? "" : " (" + w.reason + ")");
      if (!array_job.empty()) {
        const CommandResult a = run_command({"squeue", "-h", "-r", "-j", array_job, "-o", "%T"});
        std::map<std::string, int> n;
        std::stringstream as(a.out);
        for (std::string l; std::getline(as, l);)
          if (!trim(l).empty()) ++n[trim(l)];
        std::string counts;
        for (const auto& [st, c] : n)
          counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", c, st);
        note +=
            fmt::format("; array {}: {}", array_job, counts.empty() ? "no task queued" : counts);
      }
      if (note != last_note) spdlog::info("waiting: {}", note);
      last_note = note;
    }
    if (timeout_s > 0 && elapsed() > timeout_s) {
      w.waited_s = elapsed();
      return w;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
  }
  w.left_queue = true;
  w.waited_s = elapsed();
  w.state.clear();
  w.reason.clear();
  const CommandResult s = run_command({"scontrol", "-o", "show", "job", job_id});
  if (s.status == 0) {
    for (const SlurmJob& j : parse_scontrol_jobs(s.out)) {
      w.state = j.state;
      w.exit_code = j.exit_code;
      w.reason = j.reason;
    }
  }
  return w;
}

std::size_t mark_task_jobs_failed(const std::string& db, const std::string& campaign, int shards,
                                  const std::vector<std::pair<int, std::string>>& task_reasons) {
  if (task_reasons.empty()) return 0;
  WriterLock lock(db);
  CampaignStore store(db);
  SQLite::Database& d = store.db();
  SQLite::Transaction t(d);
  std::size_t n = 0;
  const std::string now = utc_now();
  for (const auto& [task, reason] : task_reasons) {
    SQLite::Statement q(
        d,
        "UPDATE jobs SET status = 'failed', error = ?, error_kind = 'slurm', finished_at = ? "
        "WHERE status IN ('pending', 'running') AND job_id IN (SELECT cj.job_id FROM "
        "campaign_jobs cj JOIN campaigns c ON c.id = cj.campaign_id WHERE c.name = ? AND "
        "cj.position % ? = ?)");
    q.bind(1, reason);
    q.bind(2, now);
    q.bind(3, campaign);
    q.bind(4, shards);
    q.bind(5, task);
    n += static_cast<std::size_t>(q.exec());
  }
  t.commit();
  return n;
}

nlohmann::ordered_json record_array_tasks(const std::string& folder, const std::string& db,
                                          const std::string& array_job,
                                          const std::vector<int>& submitted) {
  const std::string record_path = folder + "/submission.json";
  if (!fs::exists(record_path))
    throw std::invalid_argument(record_path +
                                ": not a campaign folder of `rockcut submit --slurm`");
  const nlohmann::ordered_json record = nlohmann::ordered_json::parse(read_text(record_path));
  const std::string campaign = record.at("study").get<std::string>();
  const int shards = record.at("shards").get<int>();
  std::set<int> task_ids(submitted.begin(), submitted.end());
  if (task_ids.empty() && record.contains("submissions"))
    for (const auto& sub : record["submissions"])
      if (sub.value("array_job", "") == array_job)
        for (int t : parse_task_ranges(sub.value("tasks", ""))) task_ids.insert(t);

  // What scontrol still knows (it forgets a job MinJobAge seconds after it ended)...
  std::map<int, SlurmJob> known;
  const CommandResult r = run_command({"scontrol", "-o", "show", "job", array_job});
  const bool scontrol_ok = r.status == 0 || r.err.find("Invalid job id") != std::string::npos;
  if (r.status != 0 && !scontrol_ok)
    spdlog::warn("scontrol show job {} failed ({}): {}; using the tasks' own records", array_job,
                 r.status, trim(r.err));
  if (r.status == 0)
    for (const SlurmJob& j : parse_scontrol_jobs(r.out))
      if (j.array_job_id == array_job && j.task >= 0) {
        known[j.task] = j;
        task_ids.insert(j.task);
      }

  nlohmann::ordered_json out;
  out["array_job"] = array_job;
  out["recorded_at"] = utc_now();
  if (!scontrol_ok) out["scontrol_error"] = trim(r.err);
  nlohmann::ordered_json tasks = nlohmann::ordered_json::array();
  std::vector<std::pair<int, std::string>> dead;
  for (int task : task_ids) {
    // ...and what the task's script wrote when it started and ended.
    const std::string mark = fmt::format("{}/tasks/{}_{}", folder, array_job, task);
    const std::string started = trim(read_text(mark + ".started"));
    const std::string ended = trim(read_text(mark + ".exit"));
    const std::string log = fmt::format("{}/logs/task-{}_{}.out", folder, array_job, task);
    nlohmann::ordered_json t;
    t["task"] = task;
    for (const char* k : {"source", "job_id", "state", "reason", "exit_code", "run_time"})
      t[k] = "";
    t["started"] = started;
    std::string outcome, why;
    if (const auto it = known.find(task); it != known.end()) {
      const SlurmJob& j = it->second;
      t["source"] = "scontrol";
      t["job_id"] = j.job_id;
      t["state"] = j.state;
      t["reason"] = j.reason;
      t["exit_code"] = j.exit_code;
      t["run_time"] = j.run_time;
      outcome = j.outcome();
      why = fmt::format("ended {} (exit code {}, reason {})", j.state, j.exit_code, j.reason);
    } else {
      t["source"] = "task";
      t["job_id"] = fmt::format("{}_{}", array_job, task);
      if (!ended.empty()) {
        const std::string code = ended.substr(0, ended.find(' '));
        t["state"] = "EXITED";
        t["exit_code"] = code + ":0";
        outcome = code == "0" ? "ok" : code == "4" ? "jobs-failed" : "failed";
        why = fmt::format("exited with status {}", code);
      } else if (!started.empty()) {
        t["state"] = "UNKNOWN";
        // Killed with its script (time limit, memory, node failure, scancel): it never said how it
        // ended.
        outcome = scontrol_ok ? "failed" : "unfinished";
        why = fmt::format(
            "started ({}) and never reported an end: time limit, memory, node failure or "
            "scancel (scontrol no longer knows it)",
            started);
      } else {
        t["state"] = "UNKNOWN";
        outcome = "never-ran";
      }
    }
    t["outcome"] = outcome;
    t["log"] = log;
    if (outcome == "failed")
      dead.emplace_back(task,
                        fmt::format("Slurm array task {}_{} {} before this job finished; log: {}",
                                    array_job, task, why, log));
    tasks.push_back(t);
  }
  out["tasks"] = tasks;
  out["jobs_marked_failed"] = mark_task_jobs_failed(db, campaign, shards, dead);
  write_text(fmt::format("{}/tasks-{}.json", folder, array_job), out.dump(2) + "\n");
  return out;
}

}  // namespace rockcut
