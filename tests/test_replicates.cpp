// Replicates chosen from the measured scatter (campaign/replicates.h): the rule worked by
// hand on made-up results, the study file's form and its errors, and a tiny 2D study run
// round by round to its max and replayed.
#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "campaign/replicates.h"
#include "campaign/study.h"
#include "core/base/version.h"
#include "support.h"

namespace rockcut {
namespace {

std::string adaptive_study(const std::string& rule, const std::string& kind = "cut") {
  return "study: adaptive\nkind: " + kind +
         "\ndefaults: {dim: 2d, fidelity: test, cut_length_mm: 3, velocity_m_s: 4, doc_mm: 1}\n"
         "factors:\n  confinement_mpa: [0, 5]\nreplicates: " +
         rule + "\n";
}

TEST(Replicates, AStudyStartsEachPointWithMinAndResolvesItsMaxSeeds) {
  const Study s = parse_study(adaptive_study("{min: 3, max: 8, precision_pct: 10}"), "a.yaml");
  EXPECT_TRUE(s.replicates.adaptive());
  ASSERT_EQ(s.point_replicates.size(), 2u);
  ASSERT_EQ(s.jobs.size(), 6u);  // 3 a point, point by point
  for (std::size_t p = 0; p < 2; ++p) {
    ASSERT_EQ(s.point_replicates[p].size(), 8u);
    for (std::size_t k = 0; k < 8; ++k)
      EXPECT_EQ(s.point_replicates[p][k].params["seed"].get<int>(), static_cast<int>(k + 1));
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_EQ(s.jobs[3 * p + k].id, s.point_replicates[p][k].id);
  }
  const Study more = with_replicates(s, {5, 3});
  ASSERT_EQ(more.jobs.size(), 8u);
  EXPECT_EQ(more.jobs[4].id, s.point_replicates[0][4].id);
  EXPECT_EQ(more.jobs[5].id, s.point_replicates[1][0].id);
  // A fixed count is what it was: every seed in jobs, nothing to grow.
  const Study fixed = parse_study(adaptive_study("3"), "f.yaml");
  EXPECT_FALSE(fixed.replicates.adaptive());
  EXPECT_EQ(fixed.jobs.size(), 6u);
  EXPECT_TRUE(fixed.point_replicates.empty());
}

TEST(Replicates, TheRuleIsCheckedWhereTheFileSaysIt) {
  auto error = [](const std::string& text) {
    try {
      parse_study(text, "bad.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(adaptive_study("{min: 4, max: 3, precision_pct: 10}"))
                .find("replicates.max: max (3) is below min (4)"),
            std::string::npos);
  EXPECT_NE(error(adaptive_study("{min: 3, max: 6}")).find("replicates"), std::string::npos);
  EXPECT_NE(error(adaptive_study("{min: 3, max: 6, precision_pct: 0}")).find("replicates"),
            std::string::npos);
  EXPECT_NE(error(adaptive_study("{min: 1, max: 6, precision_pct: 5}")).find("replicates"),
            std::string::npos);
}

// By hand: point 0 has E 90 / 100 / 110 (sd 10, +-24.8 % at n = 3), whose spread needs 7
// for +-10 % (t(0.975, 6) 10 / sqrt 7 = 9.25), so it asks 4 more and gets 3 (a round at
// most doubles the count); M 1.0 / 1.1 / 1.2 (+-22.6 %) would need 6. Point 1 has E 100 / 101 / 99
// and M 1.00 / 1.01 / 0.99 (+-2.5 %): done at 3.
TEST(Replicates, EachPointGetsWhatItsSpreadAsksForAtMostDoubledAndCappedByMax) {
  const Study s = parse_study(adaptive_study("{min: 3, max: 8, precision_pct: 10}"), "a.yaml");
  std::map<std::string, ReplicateValues> done;
  const double e0[] = {90, 100, 110}, m0[] = {1.0, 1.1, 1.2}, e1[] = {100, 101, 99},
               m1[] = {1.0, 1.01, 0.99};
  for (std::size_t k = 0; k < 3; ++k) {
    done[s.point_replicates[0][k].id] = {e0[k], m0[k]};
    done[s.point_replicates[1][k].id] = {e1[k], m1[k]};
  }
  std::vector<PointReplicates> next = next_replicates(s, {3, 3}, done);
  ASSERT_EQ(next.size(), 2u);
  EXPECT_EQ(next[0].label, "confinement_mpa=0");
  EXPECT_EQ(next[0].finished, 3u);
  EXPECT_EQ(next[0].next, 6u);
  EXPECT_NEAR(next[0].e_ci95_pct, 4.302652729749464 * 10.0 / std::sqrt(3.0), 1e-9);
  EXPECT_FALSE(next[0].at_max);
  EXPECT_EQ(next[1].next, 3u);
  // Three more alike (E 90 / 100 / 110 again): sd 8.94 at n = 6, and t(0.975, 5) 8.944 /
  // sqrt 6 = 9.39 is within +-10: point 0 is done at 6.
  for (std::size_t k = 3; k < 6; ++k) done[s.point_replicates[0][k].id] = {e0[k - 3], m0[k - 3]};
  next = next_replicates(s, {6, 3}, done);
  EXPECT_EQ(next[0].next, 6u);
  // At +-1 % nothing short of hundreds would do: the point stops at max, flagged.
  const Study tight = parse_study(adaptive_study("{min: 3, max: 8, precision_pct: 1}"), "t.yaml");
  std::map<std::string, ReplicateValues> all;
  for (std::size_t k = 0; k < 8; ++k) all[tight.point_replicates[0][k].id] = {e0[k % 3], m0[k % 3]};
  next = next_replicates(tight, {8, 8}, all);
  EXPECT_EQ(next[0].next, 8u);
  EXPECT_TRUE(next[0].at_max);
  // Failed replicates give nothing: with one of three finished, two more are needed before
  // there is a spread; with none finished at max, the point stays.
  std::map<std::string, ReplicateValues> one = {{s.point_replicates[0][0].id, {100, 1}}};
  next = next_replicates(s, {3, 8}, one);
  EXPECT_EQ(next[0].finished, 1u);
  EXPECT_EQ(next[0].next, 4u);
  EXPECT_EQ(next[1].next, 8u);
  EXPECT_TRUE(std::isnan(next[1].e_ci95_pct));
}

// --set replicates=N: the study's own seeds 1..N at each point (the first jobs of a study
// with more), a fixed count in place of a rule; a suite passes it to every member; a bad
// count is refused by the schema, naming the key.
TEST(Replicates, TheCommandLineSetsTheCountAndKeepsTheSeedsJobs) {
  const Study six = parse_study(adaptive_study("6"), "a.yaml");
  const Study three = parse_study(adaptive_study("6"), "a.yaml", "", {"replicates=3"});
  ASSERT_EQ(six.jobs.size(), 12u);
  ASSERT_EQ(three.jobs.size(), 6u);
  std::set<std::string> ids;
  for (const JobSpec& j : six.jobs) ids.insert(j.id);
  for (const JobSpec& j : three.jobs) {
    EXPECT_TRUE(ids.count(j.id)) << j.label();
    EXPECT_LE(j.params.at("seed").get<int>(), 3);
  }
  const Study fixed = parse_study(adaptive_study("{min: 3, max: 8, precision_pct: 10}"), "a.yaml",
                                  "", {"replicates=2"});
  EXPECT_FALSE(fixed.replicates.adaptive());
  EXPECT_EQ(fixed.jobs.size(), 4u);
  try {
    parse_study(adaptive_study("6"), "a.yaml", "", {"replicates=0"});
    ADD_FAILURE() << "replicates=0 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("replicates"), std::string::npos) << e.what();
  }
}

class AdaptiveCampaign : public testing_support::ScratchDirTest {};

// A suite lists its jobs once: a member that grows round by round is refused by name.
TEST_F(AdaptiveCampaign, ASuiteRefusesAMemberThatChoosesItsReplicates) {
  std::ofstream(file("member.yaml")) << adaptive_study("{min: 3, max: 6, precision_pct: 10}");
  std::ofstream(file("suite.yaml")) << "study: s\nkind: suite\nstudies: [member.yaml]\n";
  try {
    load_study(file("suite.yaml"));
    ADD_FAILURE() << "the suite was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("member.yaml chooses its replicates"), std::string::npos)
        << e.what();
  }
}

// The same member in a suite run with --set replicates=N: fixed, so the suite takes it.
TEST_F(AdaptiveCampaign, ASuitePassesTheCommandLinesReplicatesToItsMembers) {
  std::ofstream(file("member.yaml")) << adaptive_study("{min: 3, max: 6, precision_pct: 10}");
  std::ofstream(file("suite.yaml")) << "study: s\nkind: suite\nstudies: [member.yaml]\n";
  const Study s = load_study(file("suite.yaml"), "", {"replicates=2", "cut_length_mm=2"});
  ASSERT_EQ(s.jobs.size(), 4u);
  EXPECT_EQ(s.jobs[0].params.at("cut_length_mm"), 2.0);  // a default, to every member
}

// At +-0.5 % no point of a 3 mm test cut settles: round one runs 2 a point, round two
// doubles to the max of 4, and a second run replays the rounds from the stored results
// without running anything.
TEST_F(AdaptiveCampaign, RunsRoundByRoundToTheMaxAndReplaysTheRounds) {
  const Study s = parse_study(adaptive_study("{min: 2, max: 4, precision_pct: 0.5}"), "a.yaml");
  RunOptions o;
  o.quiet = true;
  o.write_files = false;
  o.cache_dir = file("specimens");
  const std::string db = file("a.db");
  const RunSummary first = run_adaptive_study(s, db, o);
  EXPECT_EQ(first.planned, 8u);
  EXPECT_EQ(first.ran, 8u);
  EXPECT_EQ(first.succeeded, 8u);
  {
    SQLite::Database d(db, SQLite::OPEN_READONLY);
    EXPECT_EQ(d.execAndGet("SELECT COUNT(*) FROM cut_results WHERE pass = 1").getInt(), 8);
    EXPECT_EQ(d.execAndGet("SELECT COUNT(DISTINCT seed) FROM v_cut_results").getInt(), 4);
    // The view carries each job's threads: a point's cost in core-seconds.
    EXPECT_EQ(d.execAndGet("SELECT COUNT(*) FROM v_cut_results WHERE threads >= 1").getInt(), 8);
    // And the physics it ran on: rows of another model are not pooled with these.
    SQLite::Statement q(d, "SELECT COUNT(*) FROM v_cut_results WHERE physics_version = ?");
    q.bind(1, std::string(kPhysicsVersion));
    ASSERT_TRUE(q.executeStep());
    EXPECT_EQ(q.getColumn(0).getInt(), 8);
  }
  // Where the database stands: two rounds decided, nothing asked for (both at max).
  ReplicateState st = replicate_state(s, finished_values(db, s));
  EXPECT_EQ(st.rounds, 2);
  EXPECT_EQ(st.counts, (std::vector<std::size_t>{4, 4}));
  EXPECT_EQ(st.jobs_next, 0u);
  // A database with the first round only: the next round is the doubling to 4 a point;
  // with no database, nothing is decided.
  const std::string round_one = file("first.db");
  run_study(with_replicates(s, {2, 2}), round_one, o);
  st = replicate_state(s, finished_values(round_one, s));
  EXPECT_EQ(st.rounds, 1);
  EXPECT_EQ(st.counts, (std::vector<std::size_t>{2, 2}));
  EXPECT_EQ(st.jobs_next, 4u);
  EXPECT_GT(st.core_s_next, 0.0);
  // A failed job settles its round as a finished one does: round one is decided, and its
  // point, with one replicate finished, asks for one more (a spread needs two); the
  // other point still doubles.
  {
    SQLite::Database d(round_one, SQLite::OPEN_READWRITE);
    const std::string id = s.point_replicates[0][0].id;
    SQLite::Statement del(d, "DELETE FROM cut_results WHERE job_id = ?");
    del.bind(1, id);
    del.exec();
    SQLite::Statement fail(d, "UPDATE jobs SET status = 'failed' WHERE job_id = ?");
    fail.bind(1, id);
    fail.exec();
  }
  st = replicate_state(s, finished_values(round_one, s));
  EXPECT_EQ(st.rounds, 1);
  ASSERT_EQ(st.next.size(), 2u);
  EXPECT_EQ(st.next[0].finished, 1u);
  EXPECT_EQ(st.next[0].next, 3u);
  EXPECT_EQ(st.next[1].next, 4u);
  EXPECT_EQ(st.jobs_next, 3u);
  // Resumed from there, the run does only what the later rounds add: the failed job stays
  // failed (skipped, counted as tried), point 0 grows to its max of 4 in two rounds.
  const RunSummary resumed = run_adaptive_study(s, round_one, o);
  EXPECT_EQ(resumed.ran, 4u);
  EXPECT_EQ(resumed.skipped_failed, 1u);
  EXPECT_EQ(resumed.rounds, 3);
  st = replicate_state(s, finished_values(file("none.db"), s));
  EXPECT_EQ(st.rounds, 0);
  EXPECT_EQ(st.jobs_next, 0u);
  const RunSummary again = run_adaptive_study(s, db, o);
  EXPECT_EQ(again.ran, 0u);
  EXPECT_EQ(again.already_done, 8u);
  EXPECT_EQ(again.planned, 8u);
  RunOptions shard = o;
  shard.shard_count = 2;
  EXPECT_THROW(run_adaptive_study(s, db, shard), std::invalid_argument);
}

}  // namespace
}  // namespace rockcut
