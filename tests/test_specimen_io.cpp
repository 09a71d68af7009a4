#include <H5Cpp.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <latch>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "campaign/slurm.h"
#include "core/rock/specimen_io.h"
#include "tests/support.h"

namespace rockcut {
namespace {

namespace fs = std::filesystem;

using SpecimenIoTest = testing_support::ScratchDirTest;

Specimen random_specimen(std::size_t n, std::size_t m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Specimen s;
  s.dim = 3;
  s.box_lo = Vec3(-0.1, -0.2, -0.3);
  s.box_hi = Vec3(0.1, 0.2, 0.3 + 1e-17);
  for (std::size_t k = 0; k < n; ++k) {
    s.position.emplace_back(u(rng), u(rng), u(rng));
    s.radius.push_back(1e-3 * (1.5 + u(rng)));
    s.zone.push_back(static_cast<std::int32_t>(rng() % 3) - 1);
  }
  for (std::size_t k = 0; k < m; ++k) {
    BondRecord b;
    b.i = static_cast<std::uint32_t>(rng() % n);
    b.j = static_cast<std::uint32_t>(rng() % n);
    b.radius = 5e-4 * (1.0 + u(rng));
    b.tensile_strength = 1e7 * (2.0 + u(rng));
    b.shear_strength = 1e7 * (3.0 + u(rng));
    s.bonds.push_back(b);
  }
  // Values a text or lossy conversion would not preserve bit for bit.
  if (n >= 4) {
    s.position[0] =
        Vec3(-0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max());
    s.position[1] = Vec3(std::numeric_limits<double>::infinity(),
                         std::bit_cast<double>(std::uint64_t{0x7ff8000000000123}), 0.1);
  }
  s.porosity = 0.1 + 1.0 / 3.0;
  s.key = "0123456789abcdef";
  s.material_name = "Granite \xc2\xb5 (Lac du Bonnet)";
  s.seed = 0xfedcba9876543210ULL;
  return s;
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

void expect_bit_equal(const Specimen& a, const Specimen& b) {
  EXPECT_EQ(a.dim, b.dim);
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(bits(a.box_lo[d]), bits(b.box_lo[d]));
    EXPECT_EQ(bits(a.box_hi[d]), bits(b.box_hi[d]));
  }
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.position.size(), b.position.size());
  ASSERT_EQ(a.zone.size(), b.zone.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (int d = 0; d < 3; ++d) EXPECT_EQ(bits(a.position[k][d]), bits(b.position[k][d])) << k;
    EXPECT_EQ(bits(a.radius[k]), bits(b.radius[k])) << k;
    EXPECT_EQ(a.zone[k], b.zone[k]) << k;
  }
  ASSERT_EQ(a.bonds.size(), b.bonds.size());
  for (std::size_t k = 0; k < a.bonds.size(); ++k) {
    EXPECT_EQ(a.bonds[k].i, b.bonds[k].i) << k;
    EXPECT_EQ(a.bonds[k].j, b.bonds[k].j) << k;
    EXPECT_EQ(bits(a.bonds[k].radius), bits(b.bonds[k].radius)) << k;
    EXPECT_EQ(bits(a.bonds[k].tensile_strength), bits(b.bonds[k].tensile_strength)) << k;
    EXPECT_EQ(bits(a.bonds[k].shear_strength), bits(b.bonds[k].shear_strength)) << k;
  }
  EXPECT_EQ(bits(a.porosity), bits(b.porosity));
  EXPECT_EQ(a.key, b.key);
  EXPECT_EQ(a.material_name, b.material_name);
  EXPECT_EQ(a.seed, b.seed);
}

// Asserts that `f` throws std::runtime_error whose message contains `path` and `detail`.
template <class F>
void expect_error_naming(F&& f, const std::string& path, const std::string& detail = "") {
  try {
    f();
    ADD_FAILURE() << "no exception for " << path;
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(detail), std::string::npos) << msg;
  }
}

TEST_F(SpecimenIoTest, RoundTripIsBitExact) {
  const Specimen s = random_specimen(100, 150, 42);
  const std::string path = file("s.h5");
  save_specimen(s, path);
  expect_bit_equal(s, load_specimen(path));
}

TEST_F(SpecimenIoTest, RoundTripEmptySpecimen) {
  Specimen s;
  s.dim = 2;
  s.box_hi = Vec3(1.0, 1.0, 0.0);
  const std::string path = file("empty.h5");
  save_specimen(s, path);
  const Specimen back = load_specimen(path);
  expect_bit_equal(s, back);
  EXPECT_EQ(back.size(), 0u);
}

TEST_F(SpecimenIoTest, BallsWithoutBonds) {
  const Specimen s = random_specimen(10, 0, 7);
  save_specimen(s, file("nobonds.h5"));
  expect_bit_equal(s, load_specimen(file("nobonds.h5")));
}

TEST_F(SpecimenIoTest, SaveLeavesNoTempFileAndOverwrites) {
  const std::string path = file("s.h5");
  save_specimen(random_specimen(5, 3, 1), path);
  const Specimen second = random_specimen(8, 4, 2);
  save_specimen(second, path);
  expect_bit_equal(second, load_specimen(path));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(SpecimenIoTest, SaveRejectsInconsistentSpecimen) {
  Specimen s = random_specimen(5, 3, 1);
  s.zone.pop_back();
  EXPECT_THROW(save_specimen(s, file("bad.h5")), std::invalid_argument);
  s = random_specimen(5, 3, 1);
  s.bonds[0].j = 5;
  EXPECT_THROW(save_specimen(s, file("bad.h5")), std::invalid_argument);
  EXPECT_FALSE(fs::exists(file("bad.h5")));
}

TEST_F(SpecimenIoTest, HashIsFnv1a64) {
  // Published FNV-1a 64 test vectors; these must never change, or every cache is lost.
  EXPECT_EQ(hash_key(""), "cbf29ce484222325");
  EXPECT_EQ(hash_key("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(hash_key("foobar"), "85944171f73967e8");
  const std::string h = hash_key("dim=3;box=[0,0,0]-[0.1,0.1,0.05];seed=1;material=granite");
  EXPECT_EQ(h.size(), 16u);
  EXPECT_EQ(h.find_first_not_of("0123456789abcdef"), std::string::npos);
}

TEST_F(SpecimenIoTest, HashChangesWithOneCharacter) {
  const std::string base = "dim=3;box=[0,0,0]-[0.1,0.1,0.05];seed=1;material=granite";
  const std::string h = hash_key(base);
  EXPECT_EQ(hash_key(base), h);
  for (std::size_t k = 0; k < base.size(); ++k) {
    std::string t = base;
    t[k] = static_cast<char>(t[k] ^ 1);
    EXPECT_NE(hash_key(t), h) << k;
  }
  EXPECT_NE(hash_key(base + " "), h);
}

TEST_F(SpecimenIoTest, CacheBuildsOnce) {
  const std::string cache = (dir_ / "cache" / "nested").string();
  int builds = 0;
  const auto build = [&] {
    ++builds;
    return random_specimen(20, 30, 3);
  };
  const std::string key = hash_key("spec");
  const Specimen first = cached_specimen(cache, key, build);
  EXPECT_EQ(builds, 1);
  EXPECT_TRUE(fs::exists(fs::path(cache) / (key + ".h5")));
  const Specimen second = cached_specimen(cache, key, build);
  EXPECT_EQ(builds, 1);
  expect_bit_equal(first, second);
  cached_specimen(cache, hash_key("other spec"), build);
  EXPECT_EQ(builds, 2);
}

TEST_F(SpecimenIoTest, CacheRaceAllCallersGetTheSameBits) {
  // Every thread passes the "not cached yet" check before any publishes, and each build
  // differs, as a non-deterministic packing would: all must still agree with the file.
  constexpr int kThreads = 4;
  std::latch all_building(kThreads);
  std::atomic<int> builds{0};
  std::vector<Specimen> got(kThreads);
  const std::string cache = (dir_ / "cache").string();
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k) {
    threads.emplace_back([&, k] {
      got[static_cast<std::size_t>(k)] = cached_specimen(cache, "racekey", [&] {
        ++builds;
        all_building.arrive_and_wait();
        return random_specimen(30, 40, 100 + static_cast<std::uint64_t>(k));
      });
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(builds.load(), kThreads);
  const Specimen on_disk = load_specimen((fs::path(cache) / "racekey.h5").string());
  for (const Specimen& s : got) expect_bit_equal(on_disk, s);
  EXPECT_EQ(std::distance(fs::directory_iterator(cache), fs::directory_iterator()), 1);
}

TEST_F(SpecimenIoTest, CacheRejectsKeyThatIsNotAFileName) {
  const auto build = [] { return Specimen{}; };
  EXPECT_THROW(cached_specimen(dir_.string(), "", build), std::invalid_argument);
  EXPECT_THROW(cached_specimen(dir_.string(), "../x", build), std::invalid_argument);
}

TEST_F(SpecimenIoTest, LoadMissingFileNamesIt) {
  const std::string path = file("does_not_exist.h5");
  expect_error_naming([&] { load_specimen(path); }, path, "no such file");
}

TEST_F(SpecimenIoTest, LoadGarbageNamesIt) {
  const std::string path = file("garbage.h5");
  std::ofstream(path) << "this is not an HDF5 file\n";
  expect_error_naming([&] { load_specimen(path); }, path, "not an HDF5 file");
}

TEST_F(SpecimenIoTest, LoadTruncatedFileNamesIt) {
  const std::string path = file("truncated.h5");
  save_specimen(random_specimen(100, 150, 5), path);
  fs::resize_file(path, fs::file_size(path) / 2);
  expect_error_naming([&] { load_specimen(path); }, path);
}

TEST_F(SpecimenIoTest, LoadMissingDatasetNamesIt) {
  const std::string path = file("nodataset.h5");
  save_specimen(random_specimen(10, 5, 5), path);
  {
    const H5::H5File f(path, H5F_ACC_RDWR);
    f.unlink("/bonds/shear_strength");
  }
  expect_error_naming([&] { load_specimen(path); }, path, "/bonds/shear_strength");
}

TEST_F(SpecimenIoTest, LoadWrongSizeNamesIt) {
  const std::string path = file("wrongsize.h5");
  save_specimen(random_specimen(10, 5, 5), path);
  {
    const H5::H5File f(path, H5F_ACC_RDWR);
    f.unlink("/particles/zone");
    const hsize_t n = 9;
    const std::vector<std::int32_t> zone(n, 0);
    f.createDataSet("/particles/zone", H5::PredType::STD_I32LE, H5::DataSpace(1, &n))
        .write(zone.data(), H5::PredType::NATIVE_INT32);
  }
  expect_error_naming([&] { load_specimen(path); }, path, "/particles/zone");
}

TEST_F(SpecimenIoTest, LoadOtherFormatVersionNamesIt) {
  const std::string path = file("v2.h5");
  save_specimen(random_specimen(3, 1, 5), path);
  {
    const H5::H5File f(path, H5F_ACC_RDWR);
    const std::int32_t v = 2;
    f.openGroup("/").openAttribute("format_version").write(H5::PredType::NATIVE_INT32, &v);
  }
  expect_error_naming([&] { load_specimen(path); }, path, "format_version 2");
}

TEST_F(SpecimenIoTest, LoadChangedValueFailsTheChecksum) {
  const std::string path = file("flipped.h5");
  Specimen s = random_specimen(10, 5, 5);
  save_specimen(s, path);
  {
    const H5::H5File f(path, H5F_ACC_RDWR);
    s.radius[3] = std::nextafter(s.radius[3], 1.0);  // HDF5 itself cannot notice this
    f.openDataSet("/particles/radius").write(s.radius.data(), H5::PredType::NATIVE_DOUBLE);
  }
  expect_error_naming([&] { load_specimen(path); }, path, "does not match the contents");
}

TEST_F(SpecimenIoTest, CacheRebuildsAnEntryThatCannotBeLoaded) {
  const std::string cache = (dir_ / "cache").string();
  int builds = 0;
  const auto build = [&] {
    ++builds;
    return random_specimen(200, 300, 7);
  };
  cached_specimen(cache, "key", build);
  const std::string path = (fs::path(cache) / "key.h5").string();
  fs::resize_file(path, fs::file_size(path) / 2);
  expect_bit_equal(cached_specimen(cache, "key", build), random_specimen(200, 300, 7));
  EXPECT_EQ(builds, 2);
  expect_bit_equal(load_specimen(path), random_specimen(200, 300, 7));  // replaced
  EXPECT_EQ(std::distance(fs::directory_iterator(cache), fs::directory_iterator()), 1);
  std::ofstream(path) << "not HDF5";  // a rebuild that fails fails the caller
  EXPECT_THROW(cached_specimen(cache, "key", []() -> Specimen { throw std::runtime_error("no"); }),
               std::runtime_error);
}

// The case through the real executable: `truncate -s 20000` of a cached specimen.
TEST_F(SpecimenIoTest, RockcutCutRebuildsATruncatedCachedSpecimenWithAWarning) {
  const std::string cache = file("cache");
  auto cut = [&] {
    return run_command({"env",
                        "ROCKCUT_CACHE_DIR=" + cache,
                        ROCKCUT_EXE,
                        "cut",
                        "--dim",
                        "2d",
                        "--fidelity",
                        "test",
                        "--cut-length-mm",
                        "3",
                        "--velocity-m-s",
                        "4",
                        "--doc-mm",
                        "1",
                        "--threads",
                        "1",
                        "--no-files",
                        "--quiet",
                        "--format",
                        "json"});
  };
  auto results = [](const CommandResult& r) {
    const nlohmann::json j = nlohmann::json::parse(r.out);
    nlohmann::json some;
    for (const char* k : {"particles", "bonds", "e_mpa", "ft_mean_n", "cracks_tension", "steps"})
      some[k] = j[k];
    return some.dump();
  };
  const CommandResult first = cut();
  ASSERT_EQ(first.status, 0) << first.err;
  std::vector<std::string> entries;
  for (const auto& e : fs::directory_iterator(cache)) {
    entries.push_back(e.path().string());
    fs::resize_file(e.path(), std::min<std::uintmax_t>(20000, fs::file_size(e.path()) / 2));
  }
  ASSERT_FALSE(entries.empty());
  const CommandResult second = cut();
  ASSERT_EQ(second.status, 0) << second.err;
  for (const std::string& e : entries) {
    EXPECT_NE(second.err.find(e + " is unreadable, building it again"), std::string::npos)
        << second.err;
    EXPECT_NO_THROW(load_specimen(e));
  }
  EXPECT_EQ(results(second), results(first));  // the same specimen, built again
  const CommandResult third = cut();
  ASSERT_EQ(third.status, 0) << third.err;
  EXPECT_EQ(third.err.find("unreadable"), std::string::npos) << third.err;
}

}  // namespace
}  // namespace rockcut
