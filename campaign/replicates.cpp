#include "campaign/replicates.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "campaign/ensemble_stats.h"
#include "campaign/query.h"

namespace rockcut {

namespace {

std::string point_label(const JobSpec& job) {
  Params levels = job.levels;
  levels.erase("seed");
  return levels_label(levels);
}

// The replicates a quantity's spread asks for at +-pct of its mean (0: nothing to ask).
std::size_t asked(const SampleSummary& s, double pct, double& half_width_pct) {
  const PrecisionPlan p = precision_plan(s, pct);
  half_width_pct = p.half_width_pct;
  return p.replicates_needed;
}

}  // namespace

std::vector<PointReplicates> next_replicates(const Study& study,
                                             const std::vector<std::size_t>& counts,
                                             const std::map<std::string, ReplicateValues>& done) {
  const ReplicateRule& rule = study.replicates;
  if (counts.size() != study.point_replicates.size())
    throw std::invalid_argument("next_replicates: one count a design point");
  const std::size_t max = static_cast<std::size_t>(rule.max);
  std::vector<PointReplicates> out;
  for (std::size_t p = 0; p < counts.size(); ++p) {
    const std::vector<JobSpec>& jobs = study.point_replicates[p];
    PointReplicates r;
    r.label = point_label(jobs.front());
    r.attempted = std::min(counts[p], jobs.size());
    std::vector<double> e, m;
    for (std::size_t k = 0; k < r.attempted; ++k)
      if (const auto it = done.find(jobs[k].id);
          it != done.end() && std::isfinite(it->second.e_mpa) && std::isfinite(it->second.m))
        e.push_back(it->second.e_mpa), m.push_back(it->second.m);
    r.finished = e.size();
    // Fewer than two finished (the others failed): one more at a time, until there is a
    // spread to plan from or the point has used its max.
    std::size_t wanted = r.attempted + (r.finished < 2 ? 2 - r.finished : 0);
    r.e_ci95_pct = r.m_ci95_pct = NAN;
    if (r.finished >= 2) {
      const std::size_t ne = asked(summarize(e), rule.precision_pct, r.e_ci95_pct);
      const std::size_t nm = asked(summarize(m), rule.precision_pct, r.m_ci95_pct);
      const std::size_t need = std::max(ne, nm);
      // The failed ones gave nothing: the count asked for is of finished replicates.
      if (need > r.finished) wanted = r.attempted + (need - r.finished);
    }
    const std::size_t limit =
        std::min({max, jobs.size(), 2 * std::max<std::size_t>(r.attempted, 1)});
    r.next = std::max(r.attempted, std::min(wanted, limit));
    r.at_max = wanted > r.attempted && r.attempted >= std::min(max, jobs.size());
    out.push_back(r);
  }
  return out;
}

Study with_replicates(const Study& study, const std::vector<std::size_t>& counts) {
  if (counts.size() != study.point_replicates.size())
    throw std::invalid_argument("with_replicates: one count a design point");
  Study s = study;
  s.jobs.clear();
  for (std::size_t p = 0; p < counts.size(); ++p) {
    const auto& jobs = study.point_replicates[p];
    s.jobs.insert(s.jobs.end(), jobs.begin(),
                  jobs.begin() + static_cast<std::ptrdiff_t>(std::min(counts[p], jobs.size())));
  }
  return s;
}

namespace {

// Every point's first round: min replicates (or all it has, should a point have fewer).
std::vector<std::size_t> first_counts(const Study& study) {
  std::vector<std::size_t> c;
  for (const auto& point : study.point_replicates)
    c.push_back(std::min(point.size(), static_cast<std::size_t>(study.replicates.min)));
  return c;
}

}  // namespace

std::map<std::string, ReplicateValues> finished_values(const std::string& db, const Study& s) {
  std::map<std::string, ReplicateValues> out;
  if (!std::filesystem::exists(db)) return out;
  QueryOptions q;
  q.kind = "cut";
  q.where = {"pass=1"};
  q.study = s.name;
  for (const auto& row : query_database(db, q)) {
    auto number = [&](const char* k) {
      return row.contains(k) && row[k].is_number() ? row[k].get<double>() : NAN;
    };
    out[row.at("job_id").get<std::string>()] = {number("e_mpa"), number("m")};
  }
  // A failed job is settled too (a rerun skips it unless told to retry): it stays in its
  // round with nothing to give, as run_adaptive_study counts it.
  QueryOptions f;
  f.kind = "jobs";
  f.where = {"status=failed"};
  f.study = s.name;
  for (const auto& row : query_database(db, f))
    out.try_emplace(row.at("job_id").get<std::string>(), ReplicateValues{NAN, NAN});
  return out;
}

ReplicateState replicate_state(const Study& study,
                               const std::map<std::string, ReplicateValues>& done) {
  ReplicateState st;
  st.counts = first_counts(study);
  // A round is decided once each of its jobs is settled: finished, or failed (NaN values).
  auto finished = [&](const std::vector<std::size_t>& from, const std::vector<std::size_t>& to) {
    for (std::size_t p = 0; p < to.size(); ++p)
      for (std::size_t k = from[p]; k < to[p]; ++k)
        if (!done.count(study.point_replicates[p][k].id)) return false;
    return true;
  };
  const std::vector<std::size_t> none(st.counts.size(), 0);
  if (!finished(none, st.counts)) {  // nothing to plan from until the first round is in
    st.next = next_replicates(study, st.counts, done);
    for (std::size_t p = 0; p < st.next.size(); ++p) st.next[p].next = st.counts[p];
  } else {
    for (st.rounds = 1;; ++st.rounds) {
      st.next = next_replicates(study, st.counts, done);
      std::vector<std::size_t> to(st.counts.size());
      for (std::size_t p = 0; p < to.size(); ++p) to[p] = st.next[p].next;
      if (to == st.counts || !finished(st.counts, to)) break;
      st.counts = to;
    }
  }
  for (std::size_t p = 0; p < st.next.size(); ++p)
    for (std::size_t k = st.counts[p]; k < st.next[p].next; ++k)
      ++st.jobs_next, st.core_s_next += study.point_replicates[p][k].estimate.seconds;
  return st;
}

RunSummary run_adaptive_study(const Study& study, const std::string& db_path,
                              const RunOptions& options) {
  if (!study.replicates.adaptive()) return run_study(study, db_path, options);
  if (options.shard_count != 1)
    throw std::invalid_argument(
        "--shard: replicates chosen from the scatter run on one machine (each round depends on "
        "the one before); give the study a fixed `replicates: N` to shard it");
  // A run that resumes starts at the rounds its database has decided (replicate_state
  // reads them from the stored results, as the loop below would); with --force or
  // --retry-failed those rounds' jobs may change, so they are replayed from the first.
  std::vector<std::size_t> counts = first_counts(study);
  int first_round = 1;
  if (!options.force && !options.retry_failed) {
    const ReplicateState decided = replicate_state(study, finished_values(db_path, study));
    if (decided.rounds > 0) counts = decided.counts, first_round = decided.rounds;
  }
  RunSummary total;
  const auto t0 = std::chrono::steady_clock::now();
  if (!options.quiet) {  // the ETA below is the first round's; this is the bound on the rest
    std::size_t at_max = 0;
    double core_s = 0.0;
    for (const auto& point : study.point_replicates)
      for (std::size_t k = static_cast<std::size_t>(study.replicates.min); k < point.size(); ++k)
        ++at_max, core_s += point[k].estimate.seconds;
    spdlog::info(
        "{}: replicates chosen from the scatter: {} a point first, then rounds to +-{:g} % (95 %) "
        "of E and M, at most {} more job(s), ~{:.0f} core-seconds",
        study.name, study.replicates.min, study.replicates.precision_pct, at_max, core_s);
  }
  std::size_t succeeded_before = 0;  // in this run's earlier rounds
  for (int round = first_round;; ++round) {
    const Study s = with_replicates(study, counts);
    const RunSummary r = run_study(s, db_path, options);
    total.planned = r.planned;
    // Done before this run: what this round found done, less what earlier rounds did.
    total.already_done = r.already_done - std::min(r.already_done, succeeded_before);
    succeeded_before += r.succeeded;
    total.skipped_failed = r.skipped_failed;
    total.ran += r.ran, total.succeeded += r.succeeded, total.failed += r.failed;
    total.failed_total = r.failed_total;
    total.jobs = r.jobs, total.threads_per_job = r.threads_per_job;
    total.stopped_by = r.stopped_by, total.interrupted = r.interrupted;
    if (r.stopped_by != 0) break;
    const std::vector<PointReplicates> next =
        next_replicates(study, counts, finished_values(db_path, study));
    std::size_t more = 0, points = 0, short_of = 0;
    for (std::size_t p = 0; p < next.size(); ++p) {
      more += next[p].next - counts[p];
      points += next[p].next > counts[p];
      short_of += next[p].at_max;
      counts[p] = next[p].next;
    }
    total.rounds = round;
    total.points_at_max = short_of;
    if (more == 0) {
      if (!options.quiet)
        spdlog::info("{}: {} of {} point(s) within +-{:g} % (95 %) of their mean E and M{}",
                     study.name, next.size() - short_of, next.size(),
                     study.replicates.precision_pct,
                     short_of > 0 ? fmt::format("; {} stopped at the max of {} replicates",
                                                short_of, study.replicates.max)
                                  : std::string());
      for (const PointReplicates& p : next)
        if (p.at_max && !options.quiet)
          spdlog::warn("{}: {}: {} replicates ({} finished): E +-{:.0f} %, M +-{:.0f} %",
                       study.name, p.label, p.attempted, p.finished, p.e_ci95_pct, p.m_ci95_pct);
      break;
    }
    if (!options.quiet)
      spdlog::info("{}: round {}: {} point(s) wider than +-{:g} %: {} replicate(s) more",
                   study.name, round + 1, points, study.replicates.precision_pct, more);
  }
  total.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return total;
}

}  // namespace rockcut
