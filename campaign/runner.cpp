#include "campaign/runner.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <mutex>
#include <queue>

#include <fmt/format.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>
#include <spdlog/spdlog.h>

#include "campaign/progress.h"
#include "campaign/store.h"

namespace rockcut {

std::string default_database(const Study& study) {
  return std::string(ROCKCUT_SOURCE_DIR) + "/results/" + study.name + ".db";
}

namespace {

// A unit of work: build a specimen, or run a job whose specimen is built.
struct Task {
  double cost = 0.0;
  std::size_t order = 0;  // ties: design order, so scheduling is reproducible
  bool specimen = false;
  std::string key;        // specimen key
  std::size_t job = 0;    // index into the study's jobs
  bool operator<(const Task& o) const {  // priority_queue: largest first
    if (cost != o.cost) return cost < o.cost;
    return order > o.order;
  }
};

class Scheduler {
 public:
  Scheduler(const Study& study, CampaignStore& store, const RunOptions& opt, int threads_per_job,
            std::string files_dir, Progress& progress)
      : study_(study), store_(store), opt_(opt), tpj_(threads_per_job),
        files_dir_(std::move(files_dir)), progress_(progress), host_(host_name()) {}

  void add_job(std::size_t j, const std::string& specimen, double cost) {
    waiting_[specimen].push_back({cost, j, false, specimen, j});
    specimen_cost_[specimen] += cost;
    ++total_;
  }

  // Runs everything with `workers` tasks in one arena; returns (succeeded, failed).
  std::pair<std::size_t, std::size_t> run(int workers) {
    std::size_t order = 0;
    for (const auto& [key, cost] : specimen_cost_) ready_.push({cost, order++, true, key, 0});
    pending_ = ready_.size();
    tbb::task_arena arena(workers);
    arena.execute([&] {
      tbb::task_group g;
      for (int w = 0; w < workers; ++w) g.run([this] { work(); });
      g.wait();
    });
    return {succeeded_, failed_};
  }

 private:
  void work() {
    for (;;) {
      Task t;
      {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait(lock, [this] { return !ready_.empty() || pending_ == 0; });
        if (ready_.empty()) return;
        t = ready_.top();
        ready_.pop();
        if (!t.specimen) ++running_;
      }
      if (t.specimen) build(t);
      else execute(t);
    }
  }

  void build(const Task& t) {
    std::string error;
    try {
      prepare_job_specimen(study_.jobs[waiting_.at(t.key).front().job].params, tpj_, opt_.cache_dir,
                           opt_.materials_dir);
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
        spdlog::error("job {} ({}) failed: {}", study_.jobs[j.job].id, study_.jobs[j.job].label(), o.error);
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
    ctx.materials_dir = opt_.materials_dir;
    if (opt_.write_files) ctx.out_dir = files_dir_ + "/" + job.id;
    ctx.snapshots = opt_.snapshots;
    // A long job moves the log too: its done fraction counts toward the total.
    ctx.on_progress = [this, &t](double fraction) {
      std::lock_guard<std::mutex> lock(mu_);
      fraction_[t.job] = fraction;
      report();
    };
    const std::string started = utc_now();
    const JobOutcome o = execute_job(job.params, ctx);
    store_.record(job, o, started, utc_now(), host_);
    std::lock_guard<std::mutex> lock(mu_);
    fraction_.erase(t.job);
    --pending_;
    --running_;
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
    progress_.update(done, fmt::format("{} running, {} failed", running_, failed_));
  }

  const Study& study_;
  CampaignStore& store_;
  const RunOptions& opt_;
  int tpj_;
  std::string files_dir_;
  Progress& progress_;
  std::string host_;
  std::map<std::size_t, double> fraction_;  // running jobs: done fraction
  std::map<std::string, std::vector<Task>> waiting_;
  std::map<std::string, double> specimen_cost_;
  std::priority_queue<Task> ready_;
  std::size_t pending_ = 0, running_ = 0, total_ = 0, succeeded_ = 0, failed_ = 0;
  std::mutex mu_;
  std::condition_variable cv_;
};

}  // namespace

RunSummary run_study(const Study& study, const std::string& db_path, const RunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.shard_count < 1 || opt.shard_index < 0 || opt.shard_index >= opt.shard_count)
    throw std::invalid_argument(fmt::format("--shard {}/{}: the index must be in 0..{}", opt.shard_index,
                                            opt.shard_count, opt.shard_count - 1));
  WriterLock lock(db_path);
  CampaignStore store(db_path);
  std::vector<double> cost(study.jobs.size(), 0.0);
  for (std::size_t i = 0; i < study.jobs.size(); ++i) {
    try {
      cost[i] = estimate_job_cost(study.jobs[i].params, opt.materials_dir);
    } catch (const std::exception&) {
      cost[i] = 0.0;  // the job itself will say what is wrong when it runs
    }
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
    if (static_cast<int>(i % static_cast<std::size_t>(opt.shard_count)) != opt.shard_index) continue;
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
  sum.threads_per_job = opt.threads_per_job > 0 ? opt.threads_per_job : std::max(1, cores / sum.jobs);
  const std::string files_dir =
      !opt.files_dir.empty()
          ? opt.files_dir
          : (std::filesystem::path(db_path).parent_path() / study.name).string();
  Progress progress(fmt::format("run {}", study.name), static_cast<double>(n), "jobs");
  if (opt.quiet) progress.set_enabled(false);
  if (!opt.quiet)
    spdlog::info("{}: {} job(s) planned, {} done before, {} to run ({} side by side, {} thread(s) each)",
                 study.name, sum.planned, sum.already_done, n, sum.jobs, sum.threads_per_job);
  if (n > 0) {
    Scheduler s(study, store, opt, sum.threads_per_job, files_dir, progress);
    for (std::size_t i : todo) {
      std::string key;
      try {
        key = job_specimen_key(study.jobs[i].params, opt.materials_dir);
      } catch (const std::exception& e) {
        key = "unplannable:" + study.jobs[i].id;  // fails alone when its specimen is built
      }
      s.add_job(i, key, cost[i]);
    }
    const auto [ok, bad] = s.run(sum.jobs);
    sum.ran = ok + bad;
    sum.succeeded = ok;
    sum.failed = bad;
  }
  progress.finish(fmt::format("{} succeeded, {} failed", sum.succeeded, sum.failed));
  for (const JobState& s : store.jobs_of(campaign))
    if (s.status == "failed") ++sum.failed_total;
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace rockcut
