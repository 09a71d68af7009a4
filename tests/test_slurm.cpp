// Shard databases merged into a campaign database (campaign/merge.h) and studies on
// Slurm (campaign/slurm.h). The merge tests use four tiny 2D jobs run once for the
// suite, as two shards and as one local run. The SlurmCluster tests submit to a real
// Slurm cluster and run only where one is configured (SLURM_CONF set, sbatch on PATH),
// e.g. through scripts/slurm-integration.sh.
#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "campaign/merge.h"
#include "campaign/query.h"
#include "campaign/runner.h"
#include "campaign/slurm.h"
#include "campaign/store.h"
#include "support.h"

namespace rockcut {
namespace {

namespace fs = std::filesystem;
using testing_support::ScratchDirTest;

// Four 2D jobs of the test profile, ~0.15 s each (a fast cut: the machinery is tested).
std::string four_jobs(const std::string& name) {
  return "study: " + name + R"(
kind: cut
defaults: {dim: 2d, fidelity: test, cut_length_mm: 3, velocity_m_s: 4}
factors:
  confinement_mpa: [0, 5]
  doc_mm: [0.5, 1.0]
)";
}

QueryOptions result_columns() {
  QueryOptions q;
  q.columns = {"job_id", "e_mpa", "s_mpa", "ft_mean_n", "cracks_tension"};
  return q;
}

// Every row of every table, in a fixed order: equal dumps, equal databases.
std::string dump(const std::string& db) {
  SQLite::Database d(db, SQLite::OPEN_READONLY);
  std::string out;
  for (const char* t : {"campaigns", "jobs", "campaign_jobs", "cut_results", "lab_results",
                        "job_runs", "job_files"}) {
    SQLite::Statement cols(d, fmt::format("SELECT COUNT(*) FROM pragma_table_info('{}')", t));
    cols.executeStep();
    const int n = cols.getColumn(0).getInt();
    std::string order = "1";
    for (int i = 2; i <= n; ++i) order += fmt::format(", {}", i);
    SQLite::Statement q(d, fmt::format("SELECT * FROM {} ORDER BY {}", t, order));
    out += std::string(t) + ":\n";
    while (q.executeStep()) {
      for (int c = 0; c < q.getColumnCount(); ++c) {
        if (c > 0) out += '|';
        out += q.getColumn(c).getText("");
      }
      out += "\n";
    }
  }
  return out;
}

long long count(const std::string& db, const std::string& sql) {
  SQLite::Database d(db, SQLite::OPEN_READONLY);
  return d.execAndGet(sql).getInt64();
}

void exec(const std::string& db, const std::string& sql) {
  SQLite::Database d(db, SQLite::OPEN_READWRITE);
  d.exec(sql);
}

class Merge : public ScratchDirTest {
 protected:
  // Shards 0/2 and 1/2 and a local run of the same study, once for the suite.
  static void SetUpTestSuite() {
    suite_dir_ = fs::temp_directory_path() / ("rockcut_MergeSuite_" + std::to_string(::getpid()));
    fs::remove_all(suite_dir_);
    fs::create_directories(suite_dir_);
    const Study st = parse_study(four_jobs("tinymerge"), "tinymerge.yaml");
    RunOptions o;
    o.quiet = true;
    o.write_files = false;
    o.cache_dir = (suite_dir_ / "specimens").string();
    for (int i = 0; i < 2; ++i) {
      RunOptions part = o;
      part.shard_index = i;
      part.shard_count = 2;
      run_study(st, shard(i), part);
    }
    run_study(st, local(), o);
  }
  static void TearDownTestSuite() {
    std::error_code ignored;
    fs::remove_all(suite_dir_, ignored);
  }
  static std::string shard(int i) { return (suite_dir_ / fmt::format("shard-{}.db", i)).string(); }
  static std::string local() { return (suite_dir_ / "local.db").string(); }
  // A copy of a suite database to change.
  std::string copy(const std::string& from, const std::string& name) const {
    fs::copy_file(from, file(name), fs::copy_options::overwrite_existing);
    return file(name);
  }
  // The job id at a design position.
  static std::string job_at(const std::string& db, int position) {
    SQLite::Database d(db, SQLite::OPEN_READONLY);
    SQLite::Statement q(d, "SELECT job_id FROM campaign_jobs WHERE position = ?");
    q.bind(1, position);
    q.executeStep();
    return q.getColumn(0).getString();
  }
  static fs::path suite_dir_;
};

fs::path Merge::suite_dir_;

TEST_F(Merge, ShardsMergedEqualALocalRun) {
  ASSERT_EQ(count(shard(0), "SELECT COUNT(*) FROM jobs WHERE status = 'done'"), 2);
  ASSERT_EQ(count(shard(0), "SELECT COUNT(*) FROM jobs WHERE status = 'pending'"), 2);
  const std::string into = file("merged.db");
  const MergeSummary m = merge_databases({shard(0), shard(1)}, into);
  EXPECT_EQ(m.shards, 2u);
  EXPECT_EQ(m.campaigns_added, 1u);
  EXPECT_EQ(m.jobs_added, 4u);     // from shard 0: two done, two pending
  EXPECT_EQ(m.jobs_replaced, 2u);  // shard 1's done rows over those pending ones
  EXPECT_EQ(m.results_copied, 4u);
  EXPECT_EQ(m.done, 4u);
  EXPECT_EQ(m.pending, 0u);
  const auto merged = query_database(into, result_columns());
  ASSERT_EQ(merged.size(), 4u);
  EXPECT_EQ(merged.dump(), query_database(local(), result_columns()).dump());
  const auto status = database_status(into);
  ASSERT_EQ(status.size(), 1u);
  EXPECT_EQ(status[0]["done"], 4);
  // The design, provenance and files are the local run's too.
  for (const char* sql :
       {"SELECT group_concat(job_id || ':' || position || ':' || label, ',') FROM "
        "(SELECT * FROM campaign_jobs ORDER BY position)",
        "SELECT group_concat(job_id || ':' || particles || ':' || steps, ',') FROM "
        "(SELECT * FROM job_runs ORDER BY job_id)"}) {
    SQLite::Database a(into, SQLite::OPEN_READONLY), b(local(), SQLite::OPEN_READONLY);
    EXPECT_EQ(a.execAndGet(sql).getString(), b.execAndGet(sql).getString()) << sql;
  }
  EXPECT_EQ(count(into, "SELECT COUNT(*) FROM cut_results"), 4);
  // The same result whichever shard comes first.
  merge_databases({shard(1), shard(0)}, file("reversed.db"));
  EXPECT_EQ(query_database(file("reversed.db"), result_columns()).dump(), merged.dump());
}

TEST_F(Merge, MergingTwiceChangesNothing) {
  const std::string into = file("merged.db");
  merge_databases({shard(0), shard(1)}, into);
  const std::string before = dump(into);
  const MergeSummary again = merge_databases({shard(0), shard(1)}, into);
  EXPECT_FALSE(again.changed());
  EXPECT_EQ(again.jobs_added + again.jobs_replaced + again.results_copied, 0u);
  EXPECT_EQ(again.jobs_kept, 8u);
  EXPECT_EQ(dump(into), before);
  // A shard merged alone, after the fact, changes nothing either.
  EXPECT_FALSE(merge_databases({shard(1)}, into).changed());
  EXPECT_EQ(dump(into), before);
  SQLite::Database d(into, SQLite::OPEN_READONLY);
  EXPECT_EQ(d.execAndGet("PRAGMA integrity_check").getString(), "ok");
  SQLite::Statement fk(d, "PRAGMA foreign_key_check");
  EXPECT_FALSE(fk.executeStep()) << "foreign key violation in " << fk.getColumn(0).getString();
}

TEST_F(Merge, ADoneJobIsNeverReplaced) {
  const std::string into = file("merged.db");
  merge_databases({shard(0), shard(1)}, into);
  const std::string before = dump(into);
  // A later attempt of the same job failed in some shard.
  const std::string bad = copy(shard(1), "bad.db");
  const std::string id = job_at(bad, 1);
  exec(bad,
       fmt::format("DELETE FROM cut_results WHERE job_id = '{0}'; DELETE FROM job_runs WHERE "
                   "job_id = '{0}'; "
                   "DELETE FROM job_files WHERE job_id = '{0}'; UPDATE jobs SET status = 'failed', "
                   "error = 'later failure', error_kind = 'simulation', finished_at = "
                   "'2999-01-01T00:00:00Z' "
                   "WHERE job_id = '{0}'",
                   id));
  const MergeSummary m = merge_databases({bad}, into);
  EXPECT_EQ(m.jobs_replaced, 0u);
  EXPECT_EQ(dump(into), before);
  EXPECT_EQ(count(into, "SELECT COUNT(*) FROM cut_results WHERE job_id = '" + id + "'"), 1);
  // Nor by a pending one (a shard whose task never got to it).
  exec(bad, "UPDATE jobs SET status = 'pending', error = NULL, error_kind = NULL WHERE job_id = '" +
                id + "'");
  EXPECT_FALSE(merge_databases({bad}, into).changed());
  EXPECT_EQ(dump(into), before);
}

TEST_F(Merge, FinishedOrFailedRowsReplaceOpenOnes) {
  // The target holds shard 0 only: shard 1's jobs are pending there.
  const std::string into = copy(shard(0), "target.db");
  const std::string id = job_at(into, 1);
  ASSERT_EQ(
      count(into, "SELECT COUNT(*) FROM jobs WHERE status = 'pending' AND job_id = '" + id + "'"),
      1);
  // A shard in which that job failed: the failure replaces 'pending', with its reason.
  const std::string failed = copy(shard(1), "failed.db");
  exec(failed,
       fmt::format("DELETE FROM cut_results WHERE job_id = '{0}'; DELETE FROM job_runs WHERE "
                   "job_id = '{0}'; "
                   "DELETE FROM job_files WHERE job_id = '{0}'; UPDATE jobs SET status = 'failed', "
                   "error = 'it broke', error_kind = 'simulation' WHERE job_id = '{0}'",
                   id));
  merge_databases({failed}, into);
  EXPECT_EQ(count(into,
                  "SELECT COUNT(*) FROM jobs WHERE status = 'failed' AND error = 'it broke' AND "
                  "job_id = '" +
                      id + "'"),
            1);
  EXPECT_EQ(count(into, "SELECT COUNT(*) FROM jobs WHERE status = 'done'"), 3);
  // The real shard's 'done' replaces the failure, results and provenance included.
  const MergeSummary m = merge_databases({shard(1)}, into);
  EXPECT_EQ(m.jobs_replaced, 1u);
  EXPECT_EQ(m.results_copied, 1u);
  EXPECT_EQ(m.done, 4u);
  EXPECT_EQ(count(into, "SELECT COUNT(*) FROM jobs WHERE error IS NOT NULL"), 0);
  EXPECT_EQ(query_database(into, result_columns()).dump(),
            query_database(local(), result_columns()).dump());
  SQLite::Database d(into, SQLite::OPEN_READONLY);
  EXPECT_EQ(d.execAndGet("PRAGMA integrity_check").getString(), "ok");
}

TEST_F(Merge, RefusesAMissingShardAndTheTargetItself) {
  EXPECT_THROW(merge_databases({file("nope.db")}, file("t.db")), std::invalid_argument);
  const std::string t = copy(shard(0), "t.db");
  EXPECT_THROW(merge_databases({t}, t), std::invalid_argument);
  WriterLock held(file("u.db"));
  EXPECT_THROW(merge_databases({shard(0)}, file("u.db")), std::runtime_error);  // another writer
}

TEST_F(Merge, AnOlderShardIsMigratedAndMerged) {
  const std::string old = file("v1.db");
  testing_support::write_schema_v1_database(old);
  const MergeSummary m = merge_databases({old}, file("into.db"));
  EXPECT_EQ(m.done, 1u);
  SQLite::Database d(file("into.db"), SQLite::OPEN_READONLY);
  EXPECT_EQ(d.execAndGet("SELECT e_mpa FROM v_cut_results WHERE job_id = 'a1'").getDouble(), 42.0);
}

TEST_F(Merge, TheJobsOfADeadTaskAreFailedUntilItsShardIsMerged) {
  const std::string into = copy(shard(0), "target.db");
  std::vector<JobState> states = CampaignStore(into).jobs_of("tinymerge");
  EXPECT_EQ(tasks_with_work(states, 2, false), std::vector<int>{1});
  // Array task 1 timed out: its open jobs fail with the reason, task 0's stay done.
  EXPECT_EQ(
      mark_task_jobs_failed(into, "tinymerge", 2, {{1, "Slurm array task 7_1 ended TIMEOUT"}}), 2u);
  const auto st = database_status(into);
  EXPECT_EQ(st[0]["failed"], 2);
  EXPECT_EQ(st[0]["done"], 2);
  EXPECT_EQ(st[0]["failed_jobs"][0]["error_kind"], "slurm");
  EXPECT_EQ(mark_task_jobs_failed(into, "tinymerge", 2, {{1, "again"}}), 0u);  // failed already
  states = CampaignStore(into).jobs_of("tinymerge");
  EXPECT_EQ(tasks_with_work(states, 2, false), std::vector<int>{1});  // a dead task's jobs are work
  // Its shard, run again, finishes them.
  merge_databases({shard(1)}, into);
  states = CampaignStore(into).jobs_of("tinymerge");
  EXPECT_TRUE(tasks_with_work(states, 2, true).empty());
  EXPECT_EQ(database_status(into)[0]["done"], 4);
}

// How the tasks of a 4-task array ended: from a (fake) scontrol that still knows tasks 2
// (completed) and 3 (timed out), and from the markers the other tasks' scripts wrote:
// task 0 exited 0, task 1 started and was killed without a word.
TEST_F(Merge, RecordsHowTasksEndedFromScontrolOrTheTasksOwnMarkers) {
  const std::string into = copy(shard(0), "target.db");  // positions 0 and 2 done, 1 and 3 pending
  const std::string folder = file("tinymerge-slurm");
  fs::create_directories(folder + "/tasks");
  std::ofstream(folder + "/submission.json")
      << R"({"study": "tinymerge", "shards": 4, "submissions": []})";
  std::ofstream(folder + "/tasks/9_0.started") << "2024-05-01T10:00:00Z on n1 as job 10\n";
  std::ofstream(folder + "/tasks/9_0.exit") << "0 2024-05-01T10:00:09Z\n";
  std::ofstream(folder + "/tasks/9_1.started") << "2024-05-01T10:00:00Z on n2 as job 11\n";
  const std::string bin = file("bin");
  fs::create_directories(bin);
  std::ofstream(bin + "/scontrol")
      << "#!/bin/sh\n"
         "echo 'JobId=9 ArrayJobId=9 ArrayTaskId=3 JobState=TIMEOUT Reason=TimeLimit ExitCode=0:15 "
         "RunTime=00:10:01'\n"
         "echo 'JobId=12 ArrayJobId=9 ArrayTaskId=2 JobState=COMPLETED Reason=None ExitCode=0:0 "
         "RunTime=00:00:04'\n";
  fs::permissions(bin + "/scontrol", fs::perms::owner_all);
  const std::string path = std::getenv("PATH");
  setenv("PATH", (bin + ":" + path).c_str(), 1);
  const nlohmann::ordered_json r = record_array_tasks(folder, into, "9", {0, 1, 2, 3});
  setenv("PATH", path.c_str(), 1);
  ASSERT_EQ(r["tasks"].size(), 4u) << r.dump(2);
  std::vector<std::string> outcomes, sources;
  for (const auto& t : r["tasks"]) {
    outcomes.push_back(t["outcome"]);
    sources.push_back(t["source"]);
  }
  EXPECT_EQ(outcomes, (std::vector<std::string>{"ok", "failed", "ok", "failed"}));
  EXPECT_EQ(sources, (std::vector<std::string>{"task", "task", "scontrol", "scontrol"}));
  EXPECT_EQ(r["jobs_marked_failed"], 2);
  EXPECT_TRUE(fs::exists(folder + "/tasks-9.json"));
  const auto st = database_status(into);
  ASSERT_EQ(st[0]["failed_jobs"].size(), 2u);
  EXPECT_NE(st[0]["failed_jobs"][0]["error"].get<std::string>().find("task 9_1 started"),
            std::string::npos)
      << st[0]["failed_jobs"][0].dump();
  EXPECT_NE(st[0]["failed_jobs"][1]["error"].get<std::string>().find("task 9_3 ended TIMEOUT"),
            std::string::npos)
      << st[0]["failed_jobs"][1].dump();
}

TEST(SlurmScripts, TaskRangesAndWork) {
  EXPECT_EQ(parse_task_ranges("0-3,7,9-13:2%4"), (std::vector<int>{0, 1, 2, 3, 7, 9, 11, 13}));
  EXPECT_EQ(format_task_ranges({9, 0, 1, 2, 3, 7, 10}), "0-3,7,9-10");
  EXPECT_EQ(format_task_ranges({5}), "5");
  std::vector<JobState> s(6);
  for (int i = 0; i < 6; ++i) s[i].position = i, s[i].status = "done";
  s[1].status = "failed", s[1].error_kind = "simulation";
  s[4].status = "pending";
  s[5].status = "failed", s[5].error_kind = "slurm";
  EXPECT_EQ(tasks_with_work(s, 3, false), (std::vector<int>{1, 2}));
  EXPECT_EQ(tasks_with_work(s, 3, true), (std::vector<int>{1, 2}));
  EXPECT_EQ(tasks_with_work(s, 6, false), (std::vector<int>{4, 5}));
  EXPECT_EQ(tasks_with_work(s, 6, true), (std::vector<int>{1, 4, 5}));
}

TEST(SlurmScripts, ReadsHowArrayTasksEnded) {
  // `scontrol -o show job 40` after the array's tasks ended (fields cut down).
  const std::string text =
      "JobId=41 ArrayJobId=40 ArrayTaskId=1 JobName=rockcut-x UserId=root(0) JobState=COMPLETED "
      "Reason=None "
      "Dependency=(null) ExitCode=0:0 RunTime=00:00:12 TimeLimit=00:10:00 "
      "StartTime=2024-05-01T10:00:00\n"
      "JobId=42 ArrayJobId=40 ArrayTaskId=2 JobName=rockcut-x JobState=FAILED "
      "Reason=NonZeroExitCode "
      "ExitCode=4:0 RunTime=00:00:09 StartTime=2024-05-01T10:00:00\n"
      "JobId=43 ArrayJobId=40 ArrayTaskId=3 JobName=rockcut-x JobState=TIMEOUT Reason=TimeLimit "
      "ExitCode=0:15 RunTime=00:10:02 StartTime=2024-05-01T10:00:00 WorkDir=/data/with space/x\n"
      "JobId=44 ArrayJobId=40 ArrayTaskId=4 JobName=rockcut-x JobState=FAILED "
      "Reason=NonZeroExitCode "
      "ExitCode=1:0 RunTime=00:00:00 StartTime=2024-05-01T10:00:00\n"
      "JobId=40 ArrayJobId=40 ArrayTaskId=5-6 JobName=rockcut-x JobState=CANCELLED Reason=None "
      "ExitCode=0:0 RunTime=00:00:00 StartTime=2024-05-01T10:01:00\n"
      "JobId=45 ArrayJobId=40 ArrayTaskId=0 JobName=rockcut-x JobState=RUNNING Reason=None "
      "ExitCode=0:0 RunTime=00:00:03 StartTime=2024-05-01T10:00:00\n";
  const std::vector<SlurmJob> jobs = parse_scontrol_jobs(text);
  ASSERT_EQ(jobs.size(), 7u);
  std::map<int, std::string> outcome;
  for (const auto& j : jobs) {
    EXPECT_EQ(j.array_job_id, "40");
    outcome[j.task] = j.outcome();
  }
  EXPECT_EQ(outcome[0], "unfinished");
  EXPECT_EQ(outcome[1], "ok");
  EXPECT_EQ(outcome[2], "jobs-failed");  // rockcut's exit 4: the shard recorded its failures
  EXPECT_EQ(outcome[3], "failed");
  EXPECT_EQ(outcome[4], "failed");  // died at once: still ran
  EXPECT_EQ(outcome[5], "never-ran");
  EXPECT_EQ(outcome[6], "never-ran");
  EXPECT_EQ(jobs[2].exit_code, "0:15");
  EXPECT_EQ(jobs[4].job_id, "40_5");
  EXPECT_TRUE(parse_scontrol_jobs("slurm_load_jobs error: Invalid job id specified\n").empty());
}

class SlurmScriptsDir : public ScratchDirTest {};

TEST_F(SlurmScriptsDir, DryRunWritesScriptsThatRunTheShards) {
  const std::string study_file = file("tiny study.yaml");
  std::ofstream(study_file) << four_jobs("tinyscripts");
  const Study st = load_study(study_file);
  SlurmOptions o;
  o.db = file("my results/c.db");  // spaces: the scripts quote paths
  o.exe = "/bin/echo";             // so running a script prints the command it runs
  o.cache_dir = file("cache dir");
  o.shards = 3;
  o.array_max = 2;
  o.time = "30";
  o.partition = "short";
  o.cpus_per_task = 4;
  o.set = {"seed=2"};
  o.sbatch_args = {"--account=rock"};
  o.dry_run = true;
  const SlurmSubmission sub = submit_study(st, study_file, o);
  EXPECT_EQ(sub.shards, 3);
  EXPECT_EQ(sub.tasks, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(sub.jobs_side_by_side, 2);  // at most 2 jobs per task, on 4 CPUs
  EXPECT_EQ(sub.threads_per_job, 2);
  EXPECT_EQ(sub.folder, file("my results/tinyscripts-slurm"));
  EXPECT_FALSE(fs::exists(o.db));  // a dry run registers nothing
  ASSERT_EQ(sub.commands.size(), 3u);
  const nlohmann::ordered_json j = sub.to_json();
  const std::string array = j["commands"][1];
  EXPECT_NE(array.find("--array=0-2%2"), std::string::npos) << array;
  EXPECT_NE(array.find("--partition=short"), std::string::npos) << array;
  EXPECT_NE(array.find("--time=30"), std::string::npos) << array;
  EXPECT_NE(array.find("--cpus-per-task=4"), std::string::npos) << array;
  EXPECT_NE(array.find("--dependency=afterany:PREPARE_JOB"), std::string::npos) << array;
  EXPECT_NE(array.find("--account=rock"), std::string::npos) << array;
  const std::string merge = j["commands"][2];
  EXPECT_NE(merge.find("--dependency=afterany:ARRAY_JOB"), std::string::npos) << merge;
  EXPECT_NE(merge.find("merge.sh' ARRAY_JOB 0-2"), std::string::npos) << merge;

  setenv("SLURM_ARRAY_TASK_ID", "2", 1);
  setenv("SLURM_ARRAY_JOB_ID", "77", 1);
  const CommandResult task = run_command({"bash", sub.folder + "/scripts/array.sh"});
  unsetenv("SLURM_ARRAY_TASK_ID");
  unsetenv("SLURM_ARRAY_JOB_ID");
  EXPECT_EQ(task.status, 0) << task.err;
  EXPECT_EQ(task.out,
            "run " + fs::absolute(study_file).string() + " --db " + sub.folder +
                "/shard-2.db --shard 2/3 --quiet --jobs 2 --threads-per-job 2 --set seed=2\n");
  // The task says when it started and how it ended, for the merge.
  EXPECT_TRUE(fs::exists(sub.folder + "/tasks/77_2.started"));
  std::ifstream exit_mark(sub.folder + "/tasks/77_2.exit");
  std::string code;
  exit_mark >> code;
  EXPECT_EQ(code, "0");
  const CommandResult m = run_command({"bash", sub.folder + "/scripts/merge.sh", "77", "0-2"});
  EXPECT_EQ(m.out, "merge --into " + fs::absolute(o.db).string() + " --slurm-dir " + sub.folder +
                       " --slurm-array 77 --slurm-tasks 0-2\n");
  const CommandResult p = run_command({"bash", sub.folder + "/scripts/prepare.sh"});
  EXPECT_EQ(p.out, "prepare " + fs::absolute(study_file).string() + " --threads 4 --set seed=2\n");
  const std::string text = testing_support::read_text(sub.folder + "/scripts/prepare.sh");
  EXPECT_NE(text.find("export ROCKCUT_CACHE_DIR=" + shell_quote(o.cache_dir) + "\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(run_command({"bash", sub.folder + "/scripts/array.sh"}).status,
            1);  // not an array task
}

// ---------------------------------------------------------------- a real cluster

bool have_slurm() {
  const char* conf = std::getenv("SLURM_CONF");
  return conf && *conf && run_command({"sbatch", "--version"}).status == 0;
}

class SlurmCluster : public ScratchDirTest {
 protected:
  void SetUp() override {
    if (!have_slurm())
      GTEST_SKIP()
          << "no Slurm cluster (SLURM_CONF unset or no sbatch): scripts/slurm-integration.sh";
    ScratchDirTest::SetUp();
    fs::permissions(dir_, fs::perms::all,
                    fs::perm_options::add);  // slurmd runs the jobs as the submitter
    study_file_ = file("study.yaml");
  }
  CommandResult rockcut(std::vector<std::string> args) const {
    args.insert(args.begin(), ROCKCUT_EXE);
    return run_command(args);
  }
  // The same study run here, into its own database and cache.
  std::string local_run(const std::string& name) const {
    RunOptions o;
    o.quiet = true;
    o.write_files = false;
    o.cache_dir = file("specimens-local");
    run_study(load_study(study_file_), file(name), o);
    return file(name);
  }
  std::string study_file_;
};

TEST_F(SlurmCluster, SubmitWaitEqualsALocalRun) {
  std::ofstream(study_file_) << four_jobs("slurmtiny");
  const std::string db = file("campaign.db");
  const CommandResult r =
      rockcut({"submit", study_file_, "--slurm", "--db", db, "--shards", "2", "--wait",
               "--wait-timeout", "600", "--cache-dir", file("specimens"), "--format", "json"});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const nlohmann::ordered_json out = nlohmann::ordered_json::parse(r.out);
  EXPECT_EQ(out["submission"]["shards"], 2);
  EXPECT_EQ(out["submission"]["tasks"], "0-1");
  EXPECT_FALSE(out["submission"]["array_job"].get<std::string>().empty());
  EXPECT_EQ(out["merge_state"], "COMPLETED");
  EXPECT_EQ(out["status"]["done"], 4);
  EXPECT_TRUE(fs::exists(file("slurmtiny-slurm/shard-0.db")));
  EXPECT_TRUE(fs::exists(file("slurmtiny-slurm/shard-1.db")));
  EXPECT_EQ(query_database(db, result_columns()).dump(),
            query_database(local_run("local.db"), result_columns()).dump());
  SQLite::Database d(db, SQLite::OPEN_READONLY);
  EXPECT_EQ(d.execAndGet("PRAGMA integrity_check").getString(), "ok");
  // Submitting again finds nothing to do.
  const CommandResult again =
      rockcut({"submit", study_file_, "--slurm", "--db", db, "--format", "json"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(nlohmann::ordered_json::parse(again.out)["task_count"], 0);
}

TEST_F(SlurmCluster, ADeadTaskShowsInStatusAndARetryRunsOnlyIt) {
  std::ofstream(study_file_) << four_jobs("slurmdead");
  const std::string db = file("campaign.db");
  // Task 1 cannot open its database (a folder stands where it goes): it dies at once.
  fs::create_directories(file("slurmdead-slurm/shard-1.db"));
  const std::vector<std::string> submit = {
      "submit",   study_file_,   "--slurm",         "--db",     db,
      "--shards", "2",           "--no-prepare",    "--wait",   "--wait-timeout",
      "600",      "--cache-dir", file("specimens"), "--format", "json"};
  const CommandResult r = rockcut(submit);
  ASSERT_EQ(r.status, 4) << r.out << r.err;  // not every job finished
  const nlohmann::ordered_json out = nlohmann::ordered_json::parse(r.out);
  ASSERT_EQ(out["tasks_not_ok"].size(), 1u) << out.dump(2);
  EXPECT_EQ(out["tasks_not_ok"][0]["task"], 1);
  EXPECT_EQ(out["tasks_not_ok"][0]["outcome"], "failed");
  const auto st = database_status(db);
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0]["done"], 2);
  EXPECT_EQ(st[0]["failed"], 2);
  for (const auto& j : st[0]["failed_jobs"]) {
    EXPECT_EQ(j["error_kind"], "slurm");
    EXPECT_NE(j["error"].get<std::string>().find("array task"), std::string::npos) << j.dump();
  }
  const std::string array = out["submission"]["array_job"];
  EXPECT_TRUE(fs::exists(file("slurmdead-slurm/tasks-" + array + ".json")));
  const std::string finished_before =
      query_database(db,
                     [] {
                       QueryOptions q;
                       q.sql = "SELECT job_id, finished_at FROM job_runs ORDER BY job_id";
                       return q;
                     }())
          .dump();

  fs::remove(file("slurmdead-slurm/shard-1.db"));
  std::vector<std::string> retry = submit;
  retry.push_back("--retry-failed");
  const CommandResult r2 = rockcut(retry);
  ASSERT_EQ(r2.status, 0) << r2.out << r2.err;
  const nlohmann::ordered_json out2 = nlohmann::ordered_json::parse(r2.out);
  EXPECT_EQ(out2["submission"]["tasks"], "1");  // task 0's jobs are done: not submitted again
  EXPECT_EQ(out2["status"]["done"], 4);
  EXPECT_EQ(out2["status"]["failed"], 0);
  // Task 0's jobs were not run again: their provenance is as it was.
  const std::string finished_after =
      query_database(db,
                     [] {
                       QueryOptions q;
                       q.sql = "SELECT job_id, finished_at FROM job_runs ORDER BY job_id";
                       return q;
                     }())
          .dump();
  const auto before = nlohmann::ordered_json::parse(finished_before);
  for (const auto& row : before)
    EXPECT_NE(finished_after.find(row.dump()), std::string::npos) << row.dump();
  EXPECT_EQ(query_database(db, result_columns()).dump(),
            query_database(local_run("local.db"), result_columns()).dump());
}

}  // namespace
}  // namespace rockcut
