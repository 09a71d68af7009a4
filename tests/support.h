// Shared pieces of the test suite: a scratch folder per test, and the engine set up
// for hand-derived checks (no damping, one thread).
#pragma once

#include <SQLiteCpp/Database.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaign/schemas.h"
#include "core/engine/simulation.h"

namespace rockcut::testing_support {

// A whole file (a material card, a report, a log) as one string; a missing one is an error,
// not an empty text that a find() then fails on without saying why.
inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A fresh folder for each test, removed afterwards.
class ScratchDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    namespace fs = std::filesystem;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("rockcut_" + std::string(info->test_suite_name()) + "_" +
                                        std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::size_t files_in_dir() const {
    return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir_),
                                                  std::filesystem::directory_iterator()));
  }
  std::filesystem::path dir_;
};

// A campaign database as schema version 1 wrote it, with one finished cut (job 'a1',
// E = 42 MPa): what a database of an older rockcut looks like to the migrations.
inline void write_schema_v1_database(const std::string& path) {
  SQLite::Database d(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
  d.exec(std::string(kDatabaseMigrations[0].second));
  d.exec("PRAGMA user_version = 1");
  d.exec(
      "INSERT INTO jobs (job_id, kind, params_json, dim, doc_mm, status) "
      "VALUES ('a1', 'cut', '{}', '3d', 1.0, 'done')");
  d.exec("INSERT INTO cut_results (job_id, pass, e_mpa, result_json) VALUES ('a1', 1, 42.0, '{}')");
}

// Starts the built rockcut with `args` in the background, with `env` (NAME=VALUE) added to
// this environment and its stdout and stderr into `log` (default: /dev/null).
inline pid_t start_rockcut(const std::vector<std::string>& args,
                           const std::vector<std::string>& env = {},
                           const std::string& log = "/dev/null") {
  std::vector<std::string> argv = {ROCKCUT_EXE}, envv = env;
  argv.insert(argv.end(), args.begin(), args.end());
  for (char** e = environ; *e; ++e) envv.emplace_back(*e);  // the first of a name wins
  std::vector<char*> a, e;
  for (auto& s : argv) a.push_back(s.data());
  for (auto& s : envv) e.push_back(s.data());
  a.push_back(nullptr), e.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {  // only async-signal-safe calls from here
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1), dup2(fd, 2);
    execve(ROCKCUT_EXE, a.data(), e.data());
    _exit(127);
  }
  return pid;
}

// Hand checks need the undamped law of motion and a single thread.
inline SimulationParams hand_check_params(double contact_modulus, double kn_ks, double friction) {
  SimulationParams p;
  p.contact_modulus = contact_modulus;
  p.contact_kn_ks = kn_ks;
  p.friction = friction;
  p.local_damping = 0.0;
  p.threads = 1;
  p.domain_lo = Vec3::Constant(-0.05);
  p.domain_hi = Vec3::Constant(0.05);
  return p;
}

// The force-displacement laws read only x, v and w: overriding them before each step
// prescribes the motion of a ball exactly.
template <class Dim>
void prescribe(Simulation<Dim>& sim, std::uint32_t k, const Vec3& x, const Vec3& v,
               const Vec3& w = Vec3::Zero()) {
  sim.particles().x[k] = x;
  sim.particles().v[k] = v;
  sim.particles().w[k] = w;
}

}  // namespace rockcut::testing_support
