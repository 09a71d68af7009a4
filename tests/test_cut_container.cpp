// The walls that hold a cutting specimen: the block's and the slab test's (brief
// section 5), checked face by face, and a slab cut on a tiny 3D sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>

#include "core/cutting/active_surface.h"
#include "core/cutting/cut_container.h"
#include "core/cutting/cutting.h"
#include "core/rock/material.h"

namespace rockcut {
namespace {

ContainerSpec spec_3d(CutSetup setup) {
  ContainerSpec c;
  c.dim = 3;
  c.setup = setup;
  c.length = 25e-3;
  c.width = 10e-3;
  c.height = 8e-3;
  c.entry_top = 6e-3;
  c.far_top = 13e-3;
  c.stiffness = 1e9;
  return c;
}

// Distance from x to the nearest face of the named wall.
double distance_to_wall(const WallSet& w, const std::string& name, const Vec3& x) {
  const int wall = w.find_wall(name);
  EXPECT_GE(wall, 0) << name;
  double d = std::numeric_limits<double>::infinity();
  for (int fi : w.walls()[static_cast<std::size_t>(wall)].faces)
    d = std::min(d, std::abs(face_distance(w.faces()[static_cast<std::size_t>(fi)], x).distance));
  return d;
}

TEST(CutContainer, BlockSideWallsCoverTheWholeHeight) {
  WallSet w;
  add_cut_container(w, spec_3d(CutSetup::Block));
  for (const char* n : {"bottom", "entry", "far", "y-", "y+"}) EXPECT_GE(w.find_wall(n), 0) << n;
  EXPECT_NEAR(distance_to_wall(w, "y-", Vec3(12e-3, 0.0, 7.5e-3)), 0.0, 1e-12);
  EXPECT_NEAR(distance_to_wall(w, "y+", Vec3(12e-3, 10e-3, 7.5e-3)), 0.0, 1e-12);
  EXPECT_NEAR(distance_to_wall(w, "entry", Vec3(0.0, 5e-3, 5.5e-3)), 0.0, 1e-12);
}

TEST(CutContainer, SlabSideAndEntryWallsStopAtHalfHeight) {
  WallSet w;
  add_cut_container(w, spec_3d(CutSetup::Slab));
  // On the side faces below half height (4 mm) the wall is there ...
  EXPECT_NEAR(distance_to_wall(w, "y-", Vec3(12e-3, 0.0, 3.9e-3)), 0.0, 1e-12);
  EXPECT_NEAR(distance_to_wall(w, "y+", Vec3(12e-3, 10e-3, 1e-3)), 0.0, 1e-12);
  // ... above it the face is free: the wall's top edge is 3 mm below this point.
  EXPECT_NEAR(distance_to_wall(w, "y-", Vec3(12e-3, 0.0, 7e-3)), 3e-3, 1e-12);
  EXPECT_NEAR(distance_to_wall(w, "y+", Vec3(12e-3, 10e-3, 7e-3)), 3e-3, 1e-12);
  // The entry wall too (its block top, 6 mm, is above half height); the far wall stands tall.
  EXPECT_NEAR(distance_to_wall(w, "entry", Vec3(0.0, 5e-3, 5e-3)), 1e-3, 1e-12);
  EXPECT_NEAR(distance_to_wall(w, "far", Vec3(25e-3, 5e-3, 12e-3)), 0.0, 1e-12);
  // The side walls span the block's length and no more.
  EXPECT_NEAR(distance_to_wall(w, "y-", Vec3(26e-3, 0.0, 2e-3)), 1e-3, 1e-12);
}

TEST(CutContainer, SetupNamesAreCheckedAndRoundTrip) {
  for (const std::string& n : cut_setup_names()) EXPECT_EQ(cut_setup_name(cut_setup(n)), n);
  try {
    cut_setup("box");
    FAIL() << "an unknown setup was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("block, slab"), std::string::npos) << e.what();
  }
}

CutJob tiny_slab_job() {
  CutJob job;
  job.material = load_material("vosges-3d");
  job.cutter.shape = "rectangular";
  job.cutter.thickness = 10e-3;
  job.setup = CutSetup::Slab;
  job.fidelity = "test";
  job.passes = {CutPass{1e-3, 0.0}};
  job.velocity = 4.0;
  job.threads = 2;
  job.cache_dir = (std::filesystem::temp_directory_path() / "rockcut-cutting-tests").string();
  return job;
}

TEST(CutContainer, SlabIsAsWideAsTheGrooveAndRefusesWhatItCannotBe) {
  const CutJob job = tiny_slab_job();
  EXPECT_NEAR(plan_cut_block(job).width, job.cutter.width, 1e-9);
  CutJob block = job;
  block.setup = CutSetup::Block;
  EXPECT_NEAR(plan_cut_block(block).width, 2.5 * job.cutter.width, 1e-9);
  CutJob offset = job;
  offset.passes = {CutPass{1e-3, 2e-3}};
  EXPECT_THROW(validate_job(offset), std::invalid_argument);
  CutJob flat = job;
  flat.material = load_material("vosges-2d");
  flat.cutter = CutterParams{};
  flat.cutter.shape = "polyline2d";
  try {
    validate_job(flat);
    FAIL() << "a 2D slab was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("setup"), std::string::npos) << e.what();
  }
}

TEST(CutContainer, SlabCutMeetsTheWholeSampleWidth) {
  const CutResult r = run_cut(tiny_slab_job());
  ASSERT_EQ(r.passes.size(), 1u);
  const PassResult& p = r.passes[0];
  EXPECT_NEAR(r.block_width, 10e-3, 1e-9);
  // The cutter spans the sample: Ac is the rectangular closed form W d.
  EXPECT_NEAR(p.ac, ac_rectangular(10e-3, 1e-3, 0.0), 0.02 * p.ac);
  EXPECT_GT(p.metrics.ft_mean, 0.0);
  EXPECT_GT(p.cracks_tension + p.cracks_shear, 0u);
}

}  // namespace
}  // namespace rockcut
