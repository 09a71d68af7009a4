// rockcut bench's record: the counts and rates it prints must be those of the run it
// timed (no timed assertions: what the figures are, not how large).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/rock/benchmark.h"
#include "core/rock/material.h"

namespace rockcut {
namespace {

TEST(Bench, TheRecordDescribesTheRunItTimed) {
  // A 4 x 4 x 4 lattice of touching spheres: every neighbour pair overlaps and is bonded.
  const auto path = std::filesystem::temp_directory_path() / "rockcut-bench-lattice.txt";
  const double r = 0.2e-3, step = 1.99 * r;
  {
    std::ofstream out(path);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k)
          out << i * step << ' ' << j * step << ' ' << k * step << ' ' << r << '\n';
  }
  const Material m = load_material("vosges-3d");
  const Specimen s = read_packing(path.string(), m);
  EXPECT_EQ(s.size(), 64u);
  EXPECT_EQ(s.bonds.size(), 3u * 4u * 4u * 3u);  // 3 axes x 16 rows x 3 pairs a row
  const BenchResult b = run_bench(s, m, 200, 1, "lattice");
  EXPECT_EQ(b.particles, 64u);
  EXPECT_EQ(b.bonds, s.bonds.size());
  EXPECT_EQ(b.steps, 200);
  EXPECT_EQ(b.threads, 1);
  EXPECT_LE(b.rebuilds, b.steps);
  EXPECT_GT(b.wall_s, 0.0);
  EXPECT_DOUBLE_EQ(b.particle_steps_per_s, 64.0 * 200.0 / b.wall_s);
  // The median quiet step is one of the timed steps: positive, and no longer than all
  // of them together.
  EXPECT_GT(b.quiet_step_s, 0.0);
  EXPECT_LT(b.quiet_step_s, b.wall_s);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace rockcut
