#include "campaign/runner.h"

#include <fmt/format.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <queue>
#include <set>
#include <thread>

#include "campaign/interrupt.h"
#include "campaign/progress.h"
#include "campaign/store.h"
#include "core/base/data_paths.h"

namespace rockcut {

std::string default_database(const Study& study) {
  return results_dir() + "/" + study.name + ".db";
}

double stop_grace_seconds() {
  const char* env = std::getenv("ROCKCUT_STOP_GRACE_S");
  if (!env || !*env) return 5.0;
  char* end = nullptr;
  const double s = std::strtod(env, &end);
  if (*end != '\0' || !(s >= 0.0))
    throw std::invalid_argument(
        fmt::format("ROCKCUT_STOP_GRACE_S={}: not a number of seconds", env));
  return s;
}

namespace {

std::string stop_message(const std::string& study, int signal, std::size_t put_back,
                         const std::string& resume_command) {
  return fmt::format(
      "{}: stopped by {}: {} running job(s) put back to pending, finished jobs are kept; "
      "resume with: {}",
      study, signal_name(signal), put_back, resume_command);
}

// A unit of work: build a specimen, or run a job whose specimen is built.
struct Task {
  double cost = 0.0;
  std::size_t order = 0;  // ties: design order, so scheduling is reproducible
  bool specimen = false;
  std::string key;                       // specimen key
  std::size_t job = 0;                   // index into the study's jobs
  bool operator<(const Task& o) const {  // priority_queue: largest first
    if (cost != o.cost) return cost < o.cost;
    return order > o.order;
  }
};

class Scheduler {
 public:
  Scheduler(const Study& study, CampaignStore& store, const RunOptions& opt, int threads_per_job,
            std::string files_dir, Progress& progress, std::string resume_command,
            double stop_grace_s)
      : study_(study),
        store_(store),
        opt_(opt),
        tpj_(threads_per_job),
        files_dir_(std::move(files_dir)),
        progress_(progress),
        host_(host_name()),
        resume_(std::move(resume_command)),
        stop_grace_s_(stop_grace_s) {}

  void add_job(std::size_t j, const std::string& specimen, double cost) {
    waiting_[specimen].push_back({cost, j, false, specimen, j});
    specimen_cost_[specimen] += cost;
    ++total_;
  }

  // Runs everything with `workers` tasks in one arena, or until a stop signal.
  void run(int workers) {
    std::size_t order = 0;
    for (const auto& [key, cost] : specimen_cost_) ready_.push({cost, order++, true, key, 0});
    pending_ = ready_.size();
    std::atomic<bool> finished{false};
    std::thread watcher([this, &finished] { watch(finished); });
    tbb::task_arena arena(workers);
    arena.execute([&] {
      tbb::task_group g;
      for (int w = 0; w < workers; ++w) g.run([this] { work(); });
      g.wait();
    });
    finished = true;
    watcher.join();
  }

  std::size_t succeeded() const { return succeeded_; }
  std::size_t failed() const { return failed_; }
  std::size_t interrupted() const { return interrupted_; }

 private:
  void work() {
    for (;;) {
      Task t;
      {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait(lock, [this] { return !ready_.empty() || pending_ == 0 || stop_signal() != 0; });
        if (ready_.empty() || stop_signal() != 0) return;  // what is left stays pending
        t = ready_.top();
        ready_.pop();
        if (!t.specimen) running_.insert(study_.jobs[t.job].id);
      }
      if (t.specimen)
        build(t);
      else
        execute(t);
    }
  }

  void build(const Task& t) {
    std::string error;
    try {
      prepare_job_specimen(study_.jobs[waiting_.at(t.key).front().job], tpj_, opt_.cache_dir);
    } catch (const std::exception& e) {
      error = e.what();
    }
    std::lock_guard<std::mutex> lock(mu_);
    --pending_;
    for (const Task& j : waiting_.at(t.key)) {
      if (error.empty()) {
        ready_.push(j);
        ++pending_;
      } else {
        // The jobs that needed it fail with the reason; the campaign goes on.
        JobOutcome o;
        o.error = "specimen: " + error;
        o.error_kind = "specimen";
        const std::string now = utc_now();
        store_.record(study_.jobs[j.job], o, now, now, host_);
        ++failed_;
        spdlog::error("job {} ({}) failed: {}", study_.jobs[j.job].id, study_.jobs[j.job].label(),
                      o.error);
      }
    }
    report();
    cv_.notify_all();
  }

  void execute(const Task& t) {
    const JobSpec& job = study_.jobs[t.job];
    store_.mark_running(job.id, host_);
    JobContext ctx;
    ctx.threads = tpj_;
    ctx.cache_dir = opt_.cache_dir;
    if (opt_.write_files) ctx.out_dir = files_dir_ + "/" + job.id;
    ctx.snapshots = opt_.snapshots;
    // A long job moves the log too: its done fraction counts toward the total. A stop
    // signal unwinds the job from here (with no grace at all, the watcher marks it).
    ctx.on_progress = [this, &t](double fraction) {
      if (stop_grace_s_ > 0.0) throw_if_stopped();
      std::lock_guard<std::mutex> lock(mu_);
      fraction_[t.job] = fraction;
      report();
    };
    const std::string started = utc_now();
    JobOutcome o;
    try {
      o = execute_job(job, ctx);
    } catch (const Interrupted& e) {
      const int n = store_.mark_interrupted({job.id}, fmt::format("{} at {}", e.what(), utc_now()));
      std::lock_guard<std::mutex> lock(mu_);
      fraction_.erase(t.job);
      running_.erase(job.id);
      interrupted_ += static_cast<std::size_t>(n);
      cv_.notify_all();
      return;
    }
    store_.record(job, o, started, utc_now(), host_);
    std::lock_guard<std::mutex> lock(mu_);
    fraction_.erase(t.job);
    --pending_;
    running_.erase(job.id);
    if (o.ok) {
      ++succeeded_;
    } else {
      ++failed_;
      spdlog::error("job {} ({}) failed [{}]: {}", job.id, job.label(), o.error_kind, o.error);
    }
    report();
    cv_.notify_all();
  }

  void report() {  // under mu_
    double done = static_cast<double>(succeeded_ + failed_);
    for (const auto& [job, f] : fraction_) done += f;
    progress_.update(done, fmt::format("{} running, {} failed", running_.size(), failed_));
  }

  // Wakes the idle workers when a stop signal arrives; if the running jobs have not
  // stopped after the grace time (a long phase without progress reports), puts them back
  // to pending itself and leaves: no job is left 'running' for a process that is gone.
  void watch(const std::atomic<bool>& finished) {
    using namespace std::chrono;
    constexpr auto tick = milliseconds(50);
    while (!finished && wait_for_stop_signal(0.05) == 0) continue;  // wakes at once on one
    if (finished) return;
    { std::lock_guard<std::mutex> lock(mu_); }  // a worker is waiting or will see the signal
    cv_.notify_all();
    const auto deadline = steady_clock::now() + duration<double>(stop_grace_s_);
    while (!finished && steady_clock::now() < deadline) std::this_thread::sleep_for(tick);
    if (finished) return;
    const int sig = stop_signal();
    std::vector<std::string> ids;
    {
      std::lock_guard<std::mutex> lock(mu_);
      ids.assign(running_.begin(), running_.end());
    }
    const int n = store_.mark_interrupted(
        ids, fmt::format("interrupted by {} at {} (did not stop within {:g} s)", signal_name(sig),
                         utc_now(), stop_grace_s_));
    spdlog::warn("{}", stop_message(study_.name, sig, static_cast<std::size_t>(n), resume_));
    spdlog::default_logger()->flush();
    std::fflush(stdout);
    ::_exit(128 + sig);
  }

  const Study& study_;
  CampaignStore& store_;
  const RunOptions& opt_;
  int tpj_;
  std::string files_dir_;
  Progress& progress_;
  std::string host_;
  std::string resume_;
  double stop_grace_s_;
  std::set<std::string> running_;           // ids of the running jobs
  std::map<std::size_t, double> fraction_;  // running jobs: done fraction
  std::map<std::string, std::vector<Task>> waiting_;
  std::map<std::string, double> specimen_cost_;
  std::priority_queue<Task> ready_;
  std::size_t pending_ = 0, total_ = 0, succeeded_ = 0, failed_ = 0, interrupted_ = 0;
  std::mutex mu_;
  std::condition_variable cv_;
};

}  // namespace

RunSummary run_study(const Study& study, const std::string& db_path, const RunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.shard_count < 1 || opt.shard_index < 0 || opt.shard_index >= opt.shard_count)
    throw std::invalid_argument(fmt::format("--shard {}/{}: the index must be in 0..{}",
                                            opt.shard_index, opt.shard_count, opt.shard_count - 1));
  const double grace = stop_grace_seconds();
  const StopSignals stop_signals;  // before the first job is marked running
  WriterLock lock(db_path);
  CampaignStore store(db_path);
  std::vector<double> cost(study.jobs.size(), 0.0), seconds(study.jobs.size(), 0.0);
  for (std::size_t i = 0; i < study.jobs.size(); ++i) {
    cost[i] = study.jobs[i].estimate.particle_steps;
    seconds[i] = study.jobs[i].estimate.seconds;
  }
  const int campaign = store.register_study(study, cost);
  if (const int n = store.reset_interrupted(); n > 0)
    spdlog::info("{} job(s) interrupted by an earlier run will run again", n);

  RunSummary sum;
  std::vector<std::size_t> todo;
  std::vector<std::string> rerun;
  const std::vector<JobState> states = store.jobs_of(campaign);
  for (const JobState& s : states) {
    const std::size_t i = static_cast<std::size_t>(s.position);
    if (static_cast<int>(i % static_cast<std::size_t>(opt.shard_count)) != opt.shard_index)
      continue;
    ++sum.planned;
    if (s.status == "done" && !opt.force) {
      ++sum.already_done;
      continue;
    }
    if (s.status == "failed" && !opt.force && !opt.retry_failed) {
      ++sum.skipped_failed;
      continue;
    }
    if (s.status != "pending") rerun.push_back(s.id);
    todo.push_back(i);
  }
  store.mark_pending(rerun);

  const int cores = static_cast<int>(tbb::info::default_concurrency());
  const int n = static_cast<int>(todo.size());
  // Job-level parallelism first (a job scales worse than jobs do); what is left over
  // goes inside the jobs. Results do not depend on the split.
  sum.jobs = opt.jobs > 0 ? opt.jobs : std::max(1, std::min(cores, n));
  sum.threads_per_job =
      opt.threads_per_job > 0 ? opt.threads_per_job : std::max(1, cores / sum.jobs);
  const std::string files_dir =
      !opt.files_dir.empty() ? opt.files_dir
                             : (std::filesystem::path(db_path).parent_path() / study.name).string();
  Progress progress(fmt::format("run {}", study.name), static_cast<double>(n), "jobs");
  if (opt.quiet) progress.set_enabled(false);
  if (!opt.quiet) {
    spdlog::info(
        "{}: {} job(s) planned, {} done before, {} to run ({} side by side, {} thread(s) each)",
        study.name, sum.planned, sum.already_done, n, sum.jobs, sum.threads_per_job);
    // `rockcut plan`'s model, before the first job has finished (one core per job).
    double core_s = 0.0, earliest = 0.0;
    for (std::size_t i : todo) {
      core_s += seconds[i];
      earliest += study.jobs[i].estimate.seconds_earliest;
    }
    // The specimens still to build run in the same slots, before their jobs.
    const SpecimenBuild build = specimens_to_build(study.jobs, todo, opt.cache_dir);
    core_s += build.seconds;
    earliest += build.seconds;
    if (n > 0)
      spdlog::info(
          "{}: expected ~{:.0f} core-seconds{}, ETA ~{:.0f} s ({} side by side; rockcut plan){}",
          study.name, core_s,
          build.count > 0 ? fmt::format(" ({} specimen(s) to build first, ~{:.0f} of them)",
                                        build.count, build.seconds)
                          : std::string(),
          core_s / sum.jobs, sum.jobs,
          earliest < core_s ? fmt::format(", as little as ~{:.0f} s if the early stop stops "
                                          "every pass at its first look",
                                          earliest / sum.jobs)
                            : std::string());
  }
  const std::string resume =
      opt.resume_command.empty() ? "rockcut run " + study.file : opt.resume_command;
  if (n > 0) {
    Scheduler s(study, store, opt, sum.threads_per_job, files_dir, progress, resume, grace);
    for (std::size_t i : todo) s.add_job(i, study.jobs[i].specimen_key, cost[i]);
    s.run(sum.jobs);
    sum.succeeded = s.succeeded();
    sum.failed = s.failed();
    sum.ran = sum.succeeded + sum.failed;
    sum.interrupted = s.interrupted();
  }
  const std::string note = fmt::format("{} succeeded, {} failed", sum.succeeded, sum.failed);
  sum.stopped_by = stop_signal();
  if (sum.stopped_by != 0) {
    progress.stop(static_cast<double>(sum.ran),
                  fmt::format("{}, {} interrupted", note, sum.interrupted));
    spdlog::warn("{}", stop_message(study.name, sum.stopped_by, sum.interrupted, resume));
  } else {
    progress.finish(note);
  }
  for (const JobState& s : store.jobs_of(campaign))
    if (s.status == "failed") ++sum.failed_total;
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace rockcut
