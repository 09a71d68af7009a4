// Campaigns end to end on tiny 2D jobs: storage and migrations, resume, failure
// isolation, one writer at a time, kill -9 in the middle, query filters, and results
// that do not depend on how the cores are split between and inside jobs.
#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "campaign/query.h"
#include "campaign/runner.h"
#include "campaign/slurm.h"
#include "campaign/store.h"
#include "support.h"

namespace rockcut {
namespace {

using testing_support::ScratchDirTest;

// Six 2D jobs of the test profile, ~0.15 s each in Release (a fast cut: these tests
// are about the campaign machinery, and the sanitizer build runs them 20x slower).
constexpr const char* kFastCut = "{dim: 2d, fidelity: test, cut_length_mm: 3, velocity_m_s: 4}";
// ~0.7 s each: slow enough to kill a campaign between its jobs.
constexpr const char* kSlowCut = "{dim: 2d, fidelity: test, cut_length_mm: 3}";

std::string tiny_study(const std::string& extra = "", const std::string& defaults = kFastCut) {
  return std::string(R"(study: tiny
kind: cut
defaults: )") +
         defaults + R"(
factors:
  confinement_mpa: [0, 5]
  doc_mm: [0.5, 1.0, 1.5]
)" + extra;
}

class Campaign : public ScratchDirTest {
 protected:
  RunOptions options() const {
    RunOptions o;
    o.quiet = true;
    o.cache_dir = file("specimens");
    return o;
  }
  long long count(const std::string& db, const std::string& sql) const {
    SQLite::Database d(db, SQLite::OPEN_READONLY);
    return d.execAndGet(sql).getInt64();
  }
};

TEST_F(Campaign, SchemaIsMigratedToTheLatestVersion) {
  CampaignStore s(file("a.db"));
  EXPECT_EQ(s.schema_version(), CampaignStore::latest_schema_version());
  EXPECT_EQ(s.db().execAndGet("PRAGMA journal_mode").getString(), "wal");
  CampaignStore again(file("a.db"));  // reopening migrates nothing twice
  EXPECT_EQ(again.schema_version(), CampaignStore::latest_schema_version());
}

TEST_F(Campaign, AnOlderDatabaseKeepsItsResultsThroughTheMigrations) {
  const std::string db = file("v1.db");
  testing_support::write_schema_v1_database(db);
  CampaignStore s(db);
  EXPECT_EQ(s.schema_version(), CampaignStore::latest_schema_version());
  EXPECT_EQ(s.db().execAndGet("SELECT e_mpa FROM v_cut_results WHERE job_id = 'a1'").getDouble(),
            42.0);
  // Jobs from before the slab setup existed were block cuts.
  EXPECT_EQ(s.db().execAndGet("SELECT setup FROM v_cut_results WHERE job_id = 'a1'").getString(),
            "block");
  // The views are this rockcut's (schemas/views.sql), as in a database made new today.
  const auto views = [](SQLite::Database& d) {
    std::vector<std::string> sql;
    SQLite::Statement q(d,
                        "SELECT name || ': ' || sql FROM sqlite_master WHERE type = 'view' "
                        "ORDER BY name");
    while (q.executeStep()) sql.push_back(q.getColumn(0).getString());
    return sql;
  };
  CampaignStore fresh(file("fresh.db"));
  EXPECT_EQ(views(s.db()), views(fresh.db()));
  EXPECT_EQ(views(fresh.db()).size(), 3u);
}

TEST_F(Campaign, SnapshotsAreRecordedPerPassAndExist) {
  const Study st = parse_study(R"(study: snaps
kind: cut
defaults: {dim: 2d, fidelity: test, cut_length_mm: 3, velocity_m_s: 4, doc_mm: 1}
factors:
  confinement_mpa: [0]
)",
                               "snaps.yaml");
  const std::string db = file("snaps.db");
  RunOptions o = options();
  o.snapshots = true;
  ASSERT_EQ(run_study(st, db, o).succeeded, 1u);
  SQLite::Database d(db, SQLite::OPEN_READONLY);
  SQLite::Statement q(
      d, "SELECT kind, pass, path FROM job_files WHERE kind LIKE 'snapshot_%' ORDER BY kind");
  std::vector<std::string> kinds;
  while (q.executeStep()) {
    kinds.push_back(q.getColumn(0).getString());
    EXPECT_EQ(q.getColumn(1).getInt(), 1);
    EXPECT_TRUE(std::filesystem::is_regular_file(q.getColumn(2).getString()))
        << q.getColumn(2).getString();
  }
  EXPECT_EQ(kinds,
            (std::vector<std::string>{"snapshot_cracks", "snapshot_cutter", "snapshot_particles"}));
}

TEST_F(Campaign, RunsStoresAndSkipsFinishedJobs) {
  const Study st = parse_study(tiny_study(), "tiny.yaml");
  const std::string db = file("tiny.db");
  const RunSummary first = run_study(st, db, options());
  EXPECT_EQ(first.planned, 6u);
  EXPECT_EQ(first.succeeded, 6u);
  EXPECT_EQ(first.failed, 0u);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM cut_results"), 6);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM job_runs"), 6);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM job_files WHERE kind = 'signals_h5'"), 6);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM jobs WHERE status = 'done'"), 6);
  const RunSummary second = run_study(st, db, options());
  EXPECT_EQ(second.ran, 0u);
  EXPECT_EQ(second.already_done, 6u);
  RunOptions force = options();
  force.force = true;
  force.write_files = false;
  const RunSummary third = run_study(st, db, force);
  EXPECT_EQ(third.ran, 6u);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM cut_results"), 6);  // replaced, not duplicated
  // Each stored file's checksum is the file's.
  SQLite::Database d(db, SQLite::OPEN_READONLY);
  SQLite::Statement q(d, "SELECT path, checksum FROM job_files");
  while (q.executeStep())
    EXPECT_EQ(file_checksum(q.getColumn(0).getString()), q.getColumn(1).getString());
}

TEST_F(Campaign, AFailingJobIsRecordedAndTheOthersFinish) {
  // Grains of 0.01 kg/m3: the first step of their packing throws them faster than the
  // engine's 500 m/s limit, so the jobs on that card fail when their specimen is built,
  // with the reason; the others finish.
  namespace fs = std::filesystem;
  const std::string cards = file("materials");
  fs::create_directories(cards);
  fs::copy_file(ROCKCUT_SOURCE_DIR "/materials/vosges-2d.yaml", cards + "/stable.yaml");
  std::string text = testing_support::read_text(cards + "/stable.yaml");
  const auto at = text.find("density_kg_m3: 2650");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 19, "density_kg_m3: 0.01");
  std::ofstream(cards + "/light.yaml") << text;
  const Study st = parse_study(R"(study: two-cards
kind: cut
defaults: {dim: 2d, fidelity: test, cut_length_mm: 3}
factors:
  material: [stable, light]
  doc_mm: [0.5, 1.0]
)",
                               "two-cards.yaml", cards);
  ASSERT_EQ(st.jobs.size(), 4u);
  RunOptions o = options();
  const std::string db = file("two.db");
  const RunSummary r = run_study(st, db, o);
  EXPECT_EQ(r.succeeded, 2u);
  EXPECT_EQ(r.failed, 2u);
  EXPECT_EQ(r.failed_total, 2u);
  const nlohmann::ordered_json status = database_status(db);
  ASSERT_EQ(status.size(), 1u);
  EXPECT_EQ(status[0]["failed"], 2);
  ASSERT_EQ(status[0]["failed_jobs"].size(), 2u);
  EXPECT_NE(status[0]["failed_jobs"][0]["error"].get<std::string>().find("blow-up"),
            std::string::npos)
      << status[0]["failed_jobs"][0].dump();
  EXPECT_EQ(status[0]["failed_jobs"][0]["error_kind"], "specimen");
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM cut_results"), 2);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM job_runs"), 2);
  // Failed jobs are skipped unless asked for.
  EXPECT_EQ(run_study(st, db, o).ran, 0u);
  RunOptions retry = o;
  retry.retry_failed = true;
  EXPECT_EQ(run_study(st, db, retry).ran, 2u);
}

// A job is resolved once, when the study is read: it runs the card as it was then, the
// card its identity (material_key) names, also when the file is edited before it runs.
TEST_F(Campaign, AJobRunsTheCardItWasPlannedWith) {
  namespace fs = std::filesystem;
  const std::string cards = file("materials");
  fs::create_directories(cards);
  const std::string card = cards + "/card.yaml";
  fs::copy_file(ROCKCUT_SOURCE_DIR "/materials/vosges-2d.yaml", card);
  const std::string original = testing_support::read_text(card);
  const char* yaml = R"(study: one-card
kind: cut
defaults: {dim: 2d, fidelity: test, cut_length_mm: 3, material: card, doc_mm: 1.0}
)";
  const Study planned = parse_study(yaml, "one-card.yaml", cards);
  ASSERT_EQ(planned.jobs.size(), 1u);
  std::string edited = original;
  const auto at = edited.find("friction: 0.4");
  ASSERT_NE(at, std::string::npos);
  edited.replace(at, 13, "friction: 0.9");
  std::ofstream(card) << edited;
  EXPECT_NE(parse_study(yaml, "one-card.yaml", cards).jobs[0].id, planned.jobs[0].id);
  auto e_of = [](const std::string& db) {
    SQLite::Database d(db, SQLite::OPEN_READONLY);
    SQLite::Statement q(d, "SELECT e_mpa FROM cut_results");
    EXPECT_TRUE(q.executeStep());
    return q.getColumn(0).getDouble();
  };
  const RunSummary r = run_study(planned, file("planned.db"), options());
  EXPECT_EQ(r.succeeded, 1u);
  std::ofstream(card) << original;
  const Study again = parse_study(yaml, "one-card.yaml", cards);
  EXPECT_EQ(again.jobs[0].id, planned.jobs[0].id);
  run_study(again, file("again.db"), options());
  EXPECT_EQ(e_of(file("planned.db")), e_of(file("again.db")));  // the same bits
}

// The results view shows the pile's edge the cut used: the card's fitted edge when the
// job sets none (the job's column is then empty), the job's own when it sets one.
TEST_F(Campaign, TheResultsShowThePileEdgeTheCutUsed) {
  namespace fs = std::filesystem;
  const std::string cards = file("materials");
  fs::create_directories(cards);
  std::string card = testing_support::read_text(ROCKCUT_SOURCE_DIR "/materials/vosges-2d.yaml");
  // The shipped card's own edge, replaced by 0.7 mm.
  const auto at = card.find("  pile_edge_mm: ");
  ASSERT_NE(at, std::string::npos);
  card.replace(at, card.find('\n', at) - at, "  pile_edge_mm: 0.7");
  std::ofstream(cards + "/edged.yaml") << card;
  const char* yaml = R"(study: edged
kind: cut
defaults: {dim: 2d, fidelity: test, cut_length_mm: 3, velocity_m_s: 4, material: edged,
           doc_mm: 1.0, confinement_mpa: 5, confinement_loads: permeable-pile-centres}
factors:
  pile_edge_mm: [0, 0.3]
)";
  const Study study = parse_study(yaml, "edged.yaml", cards);
  ASSERT_EQ(study.jobs.size(), 2u);
  const RunSummary r = run_study(study, file("edged.db"), options());
  ASSERT_EQ(r.succeeded, 2u);
  SQLite::Database d(file("edged.db"), SQLite::OPEN_READONLY);
  SQLite::Statement q(d, "SELECT pile_edge_mm FROM v_cut_results ORDER BY pile_edge_mm");
  ASSERT_TRUE(q.executeStep());
  EXPECT_DOUBLE_EQ(q.getColumn(0).getDouble(), 0.3);  // the job's
  ASSERT_TRUE(q.executeStep());
  EXPECT_DOUBLE_EQ(q.getColumn(0).getDouble(), 0.7);  // the card's
  EXPECT_FALSE(q.executeStep());
}

TEST_F(Campaign, ImpossibleJobsAreRefusedBeforeAnythingRuns) {
  try {
    parse_study(tiny_study("points:\n  - {doc_mm: 1.0, cut_length_mm: 90}\n"), "tiny.yaml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("tiny.yaml:8:5: points[0]: job 7"), std::string::npos) << m;
    EXPECT_NE(m.find("does not fit"), std::string::npos) << m;
  }
  EXPECT_FALSE(std::filesystem::exists(file("tiny.db")));
}

TEST_F(Campaign, ASecondWriterIsRefusedWithAClearMessage) {
  const std::string db = file("tiny.db");
  WriterLock first(db);
  try {
    WriterLock second(db);
    FAIL() << "second writer accepted";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("is being written by another rockcut run"), std::string::npos) << m;
    EXPECT_NE(m.find("pid"), std::string::npos) << m;
  }
  const Study st = parse_study(tiny_study(), "tiny.yaml");
  EXPECT_THROW(run_study(st, db, options()), std::runtime_error);
}

TEST_F(Campaign, ResultsDoNotDependOnTheSplitOfCores) {
  const Study st = parse_study(tiny_study(), "tiny.yaml");
  RunOptions wide = options(), deep = options();
  wide.jobs = 2, wide.threads_per_job = 1, wide.write_files = false;
  deep.jobs = 1, deep.threads_per_job = 2, deep.write_files = false;
  run_study(st, file("wide.db"), wide);
  run_study(st, file("deep.db"), deep);
  QueryOptions q;
  q.columns = {"job_id", "e_mpa", "s_mpa", "ft_mean_n", "cracks_tension", "cracks_shear"};
  EXPECT_EQ(query_database(file("wide.db"), q).dump(), query_database(file("deep.db"), q).dump());
}

TEST_F(Campaign, QueryFiltersColumnsAndRefusesUnknownColumns) {
  const Study st = parse_study(tiny_study(), "tiny.yaml");
  const std::string db = file("tiny.db");
  RunOptions o = options();
  o.write_files = false;
  run_study(st, db, o);
  QueryOptions all;
  const auto rows = query_database(db, all);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_TRUE(rows[0].contains("e_mpa"));
  EXPECT_TRUE(rows[0].contains("confinement_mpa"));
  EXPECT_DOUBLE_EQ(rows[0]["doc_mm"].get<double>(), 0.5);  // design order
  QueryOptions f;
  f.where = {"confinement_mpa=5", "doc_mm>=1"};
  f.columns = {"doc_mm", "confinement_mpa", "e_mpa"};
  const auto some = query_database(db, f);
  ASSERT_EQ(some.size(), 2u);
  EXPECT_EQ(some[0].size(), 3u);
  for (const auto& r : some) {
    EXPECT_DOUBLE_EQ(r["confinement_mpa"].get<double>(), 5.0);
    EXPECT_GE(r["doc_mm"].get<double>(), 1.0);
  }
  QueryOptions bad;
  bad.where = {"colour=red"};
  EXPECT_THROW(query_database(db, bad), std::invalid_argument);
  QueryOptions sql;
  // Any read-only statement; the fast cut's shallow atmospheric job may meet no rock at
  // all on another build's round-off, so count results, not positive energies.
  sql.sql =
      "SELECT COUNT(*) AS n FROM v_cut_results WHERE e_mpa IS NOT NULL AND confinement_mpa = 5";
  EXPECT_EQ(query_database(db, sql)[0]["n"], 3);
  sql.sql = "DELETE FROM jobs";
  EXPECT_ANY_THROW(query_database(db, sql));
}

// SIGKILL in the middle, then again: it finishes with every job exactly once.
TEST_F(Campaign, ResumesAfterKillWithoutDuplicateOrPartialRows) {
  const std::string study = file("tiny.yaml");
  std::ofstream(study) << tiny_study("", kSlowCut);
  const std::string db = file("tiny.db");
  const std::string cache = file("specimens");
  auto start = [&] {
    return testing_support::start_rockcut({"run", study, "--db", db, "--jobs", "1", "--quiet"},
                                          {"ROCKCUT_CACHE_DIR=" + cache});
  };
  const pid_t pid = start();
  // Kill once at least two jobs are stored and the campaign is not finished; poll until
  // the child exits (a sanitizer build takes minutes where Release takes seconds).
  bool killed = false;
  int status = 0;
  bool exited = false;
  for (int i = 0; i < 36000 && !killed; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    try {
      const long long done = count(db, "SELECT COUNT(*) FROM jobs WHERE status = 'done'");
      if (done >= 2 && done < 6) kill(pid, SIGKILL), killed = true;
    } catch (const std::exception&) {
      // not created yet
    }
  }
  if (!exited) waitpid(pid, &status, 0);
  ASSERT_TRUE(killed) << "the campaign finished before it could be killed";
  EXPECT_TRUE(WIFSIGNALED(status));
  const long long before = count(db, "SELECT COUNT(*) FROM cut_results");
  EXPECT_GE(before, 2);
  EXPECT_LT(before, 6);
  const pid_t again = start();
  waitpid(again, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM cut_results"), 6);
  EXPECT_EQ(count(db, "SELECT COUNT(DISTINCT job_id) FROM cut_results"), 6);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM jobs WHERE status = 'done'"), 6);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM job_runs"), 6);
  SQLite::Database d(db, SQLite::OPEN_READONLY);
  EXPECT_EQ(d.execAndGet("PRAGMA integrity_check").getString(), "ok");
}

nlohmann::ordered_json status_json(const std::string& db) {
  const CommandResult r = run_command({ROCKCUT_EXE, "status", db, "--format", "json"});
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::ordered_json::parse(r.out);
}

// A stop signal (SIGTERM: Slurm's time limit) while a job runs, after another finished: the
// run exits 128 + the signal, leaves no job 'running' (the interrupted one is pending with
// the reason), says how to resume; a second run finishes the study. With a long grace the
// job stops itself; with none the runner marks it and leaves without waiting.
void expect_stops_cleanly(const std::string& dir, int signal, const std::string& name,
                          const std::string& grace_s) {
  const std::string study = dir + "/three.yaml", db = dir + "/three.db", log = dir + "/run.log";
  std::ofstream(study) << "study: three\nkind: cut\ndefaults: " << kSlowCut
                       << "\nfactors:\n  doc_mm: [0.5, 1.0, 1.5]\n";
  const std::vector<std::string> env = {"ROCKCUT_CACHE_DIR=" + dir + "/specimens",
                                        "ROCKCUT_STOP_GRACE_S=" + grace_s};
  const pid_t pid =
      testing_support::start_rockcut({"run", study, "--db", db, "--jobs", "1"}, env, log);
  auto count = [&](const char* sql) -> long long {
    try {
      SQLite::Database d(db, SQLite::OPEN_READONLY);
      return d.execAndGet(sql).getInt64();
    } catch (const std::exception&) {
      return -1;  // not created yet
    }
  };
  int status = 0;
  bool signalled = false;
  for (int i = 0; i < 36000 && !signalled; ++i) {  // polls for minutes: sanitizer builds are slow
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (waitpid(pid, &status, WNOHANG) == pid) break;
    if (count("SELECT COUNT(*) FROM jobs WHERE status = 'done'") >= 1 &&
        count("SELECT COUNT(*) FROM jobs WHERE status = 'running'") == 1)
      signalled = kill(pid, signal) == 0;
  }
  ASSERT_TRUE(signalled) << "the run ended before a second job was running";
  waitpid(pid, &status, 0);
  const std::string out = testing_support::read_text(log);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal, not stopped:\n" << out;
  EXPECT_EQ(WEXITSTATUS(status), 128 + signal) << out;
  EXPECT_NE(out.find("stopped by " + name), std::string::npos) << out;
  EXPECT_NE(
      out.find(fmt::format("resume with: {} run {} --db {} --jobs 1", ROCKCUT_EXE, study, db)),
      std::string::npos)
      << out;
  EXPECT_EQ(count("SELECT COUNT(*) FROM jobs WHERE status = 'running'"), 0);
  const std::string why =
      grace_s == "0" ? "% (did not stop within 0 s)" : "%Z";  // the job's own stop, or not
  EXPECT_EQ(
      count(("SELECT COUNT(*) FROM jobs WHERE status = 'pending' AND error_kind = 'interrupted' "
             "AND error LIKE 'interrupted by " +
             name + " at " + why + "'")
                .c_str()),
      1);
  const long long done = count("SELECT COUNT(*) FROM cut_results");
  EXPECT_GE(done, 1);  // what finished before is kept
  const auto st = status_json(db);
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0]["running"], 0);
  EXPECT_EQ(st[0]["interrupted"], 0);
  EXPECT_EQ(st[0]["done"], done);
  EXPECT_EQ(st[0]["pending"], 3 - done);

  const pid_t again =
      testing_support::start_rockcut({"run", study, "--db", db, "--jobs", "1"}, env);
  waitpid(again, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(count("SELECT COUNT(*) FROM jobs WHERE status = 'done'"), 3);
  EXPECT_EQ(count("SELECT COUNT(DISTINCT job_id) FROM cut_results"), 3);
}

TEST_F(Campaign, SigtermStopsTheRunningJobsAndASecondRunFinishes) {
  expect_stops_cleanly(dir_.string(), SIGTERM, "SIGTERM", "600");
}

TEST_F(Campaign, SigintStopsTheRunningJobsToo) {
  expect_stops_cleanly(dir_.string(), SIGINT, "SIGINT", "600");
}

TEST_F(Campaign, AJobThatDoesNotStopInTheGraceTimeIsMarkedAndTheRunLeaves) {
  expect_stops_cleanly(dir_.string(), SIGTERM, "SIGTERM", "0");
}

// kill -9, a crash, a node reboot: the job stays 'running' in the database; status tells
// it from a live one by its process, and the next run runs it again.
TEST_F(Campaign, ARunningJobWhoseProcessIsGoneShowsAsInterrupted) {
  const Study st = parse_study(tiny_study(), "tiny.yaml");
  const std::string db = file("tiny.db");
  const pid_t gone = fork();
  if (gone == 0) _exit(0);
  waitpid(gone, nullptr, 0);
  {
    CampaignStore s(db);
    s.register_study(st, {});
    s.mark_running(st.jobs[0].id, host_name());  // this process: alive
    s.mark_running(st.jobs[1].id, host_name());
    SQLite::Statement q(s.db(), "UPDATE jobs SET pid = ? WHERE job_id = ?");
    q.bind(1, static_cast<std::int64_t>(gone));
    q.bind(2, st.jobs[1].id);
    q.exec();
  }
  const auto status = status_json(db);
  ASSERT_EQ(status.size(), 1u);
  EXPECT_EQ(status[0]["running"], 1);
  EXPECT_EQ(status[0]["interrupted"], 1);
  EXPECT_EQ(status[0]["pending"], 4);
  ASSERT_EQ(status[0]["running_jobs"].size(), 1u);
  EXPECT_EQ(status[0]["running_jobs"][0]["job_id"], st.jobs[0].id);
  ASSERT_EQ(status[0]["interrupted_jobs"].size(), 1u);
  EXPECT_EQ(status[0]["interrupted_jobs"][0]["job_id"], st.jobs[1].id);
  EXPECT_EQ(status[0]["interrupted_jobs"][0]["pid"], gone);
  const CommandResult table = run_command({ROCKCUT_EXE, "status", db});
  EXPECT_NE(table.out.find(fmt::format("its process ({}) is gone", gone)), std::string::npos)
      << table.out;
  // The next run (which holds the writer lock, so nothing else runs them) runs both again.
  RunOptions o = options();
  o.write_files = false;
  EXPECT_EQ(run_study(st, db, o).succeeded, 6u);
}

}  // namespace
}  // namespace rockcut
