// Cutting tests on tiny 2D blocks (the `test` fidelity): bookkeeping of the forces,
// the grooves and the refusals. The physics runs live in docs/validation.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "core/cutting/cutting.h"
#include "core/engine/simulation.h"
#include "core/rock/material.h"

namespace rockcut {
namespace {

CutJob tiny_2d_job() {
  CutJob job;
  job.material = load_material("vosges-2d");
  job.cutter.shape = "polyline2d";
  job.fidelity = "test";
  job.passes = {CutPass{1e-3, 0.0}};
  job.threads = 2;
  job.cache_dir = (std::filesystem::temp_directory_path() / "rockcut-cutting-tests").string();
  return job;
}

const CutResult& tiny_2d_cut() {
  static const CutResult r = run_cut(tiny_2d_job());
  return r;
}

TEST(Cutting, PerFaceForcesSumToTheTotal) {
  const PassResult& p = tiny_2d_cut().passes.at(0);
  const Table& t = p.signals;
  const auto& ft = t.col("ft").values;
  const auto& fn = t.col("fn").values;
  ASSERT_GT(ft.size(), 50u);
  for (std::size_t i = 0; i < ft.size(); ++i) {
    double fx = 0.0, fz = 0.0;
    for (const Column& c : t.columns) {
      if (c.name.rfind("fx_", 0) == 0) fx += c.values[i];
      if (c.name.rfind("fz_", 0) == 0) fz += c.values[i];
    }
    EXPECT_NEAR(-fx, ft[i], 1e-9 * (1.0 + std::abs(ft[i])));
    EXPECT_NEAR(fz, fn[i], 1e-9 * (1.0 + std::abs(fn[i])));
  }
}

TEST(Cutting, TheCutterCutsRockAndBreaksBonds) {
  const CutResult& r = tiny_2d_cut();
  const PassResult& p = r.passes.at(0);
  EXPECT_GT(p.metrics.ft_mean, 0.0);
  EXPECT_GT(p.cracks_tension + p.cracks_shear, 0u);
  // 2D: Ac is the depth times the 1 m thickness.
  EXPECT_NEAR(p.ac, 1e-3, 1e-12);
  EXPECT_NEAR(p.metrics.e, p.metrics.ft_mean / p.ac, 1e-9 * p.metrics.e);
  EXPECT_GT(r.particles, 0u);
}

// The pass's energy budget: the cutter's work is its force times its advance, step by step,
// so it matches the recorded Ft integrated over the travel (sampled: to a few per cent);
// damping takes a part of it, never more than the cutter gave at 0 MPa.
TEST(Cutting, TheCuttersWorkIsItsForceOverItsTravelAndDampingTakesPartOfIt) {
  const PassResult& p = tiny_2d_cut().passes.at(0);
  const auto& x = p.signals.col("x").values;  // mm
  const auto& ft = p.signals.col("ft").values;
  double sampled = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i)
    sampled += 0.5 * (ft[i] + ft[i - 1]) * (x[i] - x[i - 1]) * 1e-3;
  ASSERT_GT(sampled, 0.0);
  EXPECT_NEAR(p.cutter_work, sampled, 0.05 * sampled);
  EXPECT_GT(p.damping_energy, 0.0);
  EXPECT_LT(p.damping_energy, p.cutter_work);
}

TEST(Cutting, ForcesBeforeTheBlockAreZero) {
  // Until it reaches the block's entry face the cutter moves through empty space.
  const Table& t = tiny_2d_cut().passes.at(0).signals;
  const auto& x = t.col("x").values;  // mm, lowest point from the entry face
  const auto& ft = t.col("ft").values;
  std::size_t checked = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] < -1.0) {
      EXPECT_EQ(ft[i], 0.0) << "at x = " << x[i] << " mm";
      ++checked;
    }
  EXPECT_GT(checked, 0u);
}

TEST(Cutting, ACutterInEmptySpaceFeelsNothing) {
  Simulation<Space3D> sim(SimulationParams{});
  sim.add_particle(Vec3(0.0, 0.0, 0.05), 1e-3);  // far above the cutter's path
  CutterParams c;
  const CutterGeometry g = place_cutter(c, 1e-3, 0.0, 0.0, 0.0);
  const int w = add_cutter_wall(sim.walls(), g, "cutter", 1e8, 1.0, 0.4);
  sim.walls().walls()[static_cast<std::size_t>(w)].velocity = Vec3(1.0, 0.0, 0.0);
  for (int s = 0; s < 200; ++s) {
    sim.step();
    EXPECT_EQ(sim.walls().wall_force(w), Vec3::Zero());
  }
}

TEST(Cutting, SecondPassInTheSameGrooveMeetsLessRock) {
  CutJob job = tiny_2d_job();
  job.passes = {CutPass{1e-3, 0.0}, CutPass{1e-3, 0.0}, CutPass{2e-3, 0.0}};
  const CutResult r = run_cut(job);
  ASSERT_EQ(r.passes.size(), 3u);
  EXPECT_NEAR(r.passes[0].ac, 1e-3, 1e-12);
  EXPECT_NEAR(r.passes[1].ac, 0.0, 1e-12);   // same path, same depth: nothing left
  EXPECT_NEAR(r.passes[2].ac, 1e-3, 1e-12);  // the deeper second millimetre
  // What the second cutter meets is the rubble of the first: fewer bonds to break, and
  // along most of the groove nothing to push. The median of Ft, not its mean: the
  // rubble piled where the first cutter stopped can jam against the rock in 2D, and the
  // size of that jam is chaos (it differs between builds).
  EXPECT_LT(r.passes[1].cracks_tension + r.passes[1].cracks_shear,
            r.passes[0].cracks_tension + r.passes[0].cracks_shear);
  auto median_ft_in_block = [](const PassResult& p) {
    const auto& x = p.signals.col("x").values;
    const auto& ft = p.signals.col("ft").values;
    std::vector<double> in;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i] >= 0.0) in.push_back(ft[i]);
    std::nth_element(in.begin(), in.begin() + static_cast<std::ptrdiff_t>(in.size() / 2), in.end());
    return in.at(in.size() / 2);
  };
  EXPECT_LT(median_ft_in_block(r.passes[1]), 0.5 * median_ft_in_block(r.passes[0]));
}

// The scheduler's estimate counts the coarser depth zones: it must be near the block's
// real grain count, or the longest jobs are not started first.
TEST(Cutting, CostEstimateCountsTheGrainsOfEachZone) {
  CutJob job3 = tiny_2d_job();
  job3.material = load_material("vosges-3d");
  job3.cutter.shape = "circular";
  CutJob job2 = tiny_2d_job();
  job3.fidelity = "quick";  // the test block is a few of its coarse grains across
  for (const CutJob& job : {job2, job3}) {
    const double estimated = static_cast<double>(estimate_cut_cost(job).particles);
    const double real = static_cast<double>(cut_specimen(job).size());
    EXPECT_NEAR(estimated / real, 1.0, 0.3)
        << job.material.dim << "D: " << estimated << " vs " << real;
  }
}

// The time estimate: under pressure the lamp's work on top of the balls' (same steps: the
// equilibrium is within the 5 % margin). The lamp's follows the block's surface, N^(2/3)
// (one constant for both blocks), so it weighs less on the bigger block; and a
// particle-step of a bigger block costs more (the standard block against the quick one).
TEST(Cutting, TimeEstimateCostsTheMudAndTheBlock) {
  CutJob job = tiny_2d_job();
  job.material = load_material("vosges-3d");
  job.cutter.shape = "circular";
  auto cost = [&](const char* fidelity, double confinement) {
    job.fidelity = fidelity;
    job.confinement = confinement;
    return estimate_cut_cost(job);
  };
  const CutCost dry = cost("quick", 0.0), wet = cost("quick", 20e6);
  const CutCost big_dry = cost("standard", 0.0), big_wet = cost("standard", 20e6);
  EXPECT_EQ(wet.steps, dry.steps);
  EXPECT_EQ(big_wet.steps, big_dry.steps);
  auto lamp_per_surface = [](const CutCost& w, const CutCost& d) {
    return (w.seconds - d.seconds) / static_cast<double>(w.steps) /
           std::pow(static_cast<double>(w.particles), 2.0 / 3.0);
  };
  EXPECT_GT(lamp_per_surface(wet, dry), 0.0);
  EXPECT_NEAR(lamp_per_surface(big_wet, big_dry) / lamp_per_surface(wet, dry), 1.0, 1e-9);
  EXPECT_GT(big_dry.particles, 3 * dry.particles);
  EXPECT_LT(big_wet.seconds / big_dry.seconds, wet.seconds / dry.seconds);
  EXPECT_GT(big_dry.seconds / big_dry.particle_steps, dry.seconds / dry.particle_steps);
}

// With the early stop on, the plan says the least a cut may take: every pass stopping
// once a window of the minimum steady travel fits, after the 2 r_max run-in. The block's
// end stays the estimate; without the stop the two are the same.
TEST(Cutting, TimeEstimateSaysTheLeastAnEarlyStopMayTake) {
  CutJob job = tiny_2d_job();
  job.material = load_material("vosges-3d");
  job.cutter.shape = "circular";
  job.fidelity = "quick";
  const CutCost off = estimate_cut_cost(job);
  EXPECT_EQ(off.seconds_earliest, off.seconds);
  job.precision.pct = 5.0;
  job.precision.min_steady_travel = 2e-3;
  const CutCost on = estimate_cut_cost(job);
  EXPECT_EQ(on.seconds, off.seconds);
  const CutBlock b = plan_cut_block(job);
  const double run_in = 2.0 * b.material.radius_max;
  ASSERT_GT(b.cut_length, 2e-3);
  EXPECT_NEAR(on.seconds_earliest / on.seconds, (2e-3 + run_in) / (b.cut_length + run_in), 1e-12);
  job.precision.min_steady_travel = 1.0;  // longer than the cut: no saving to promise
  EXPECT_DOUBLE_EQ(estimate_cut_cost(job).seconds_earliest, on.seconds);
}

// The step count, and so `rockcut plan` and the Slurm shards, rests on the step estimate
// (measured: 0.77 and 0.81 of the real step on these coarse blocks, 1.03 on the 3D
// thesis block of 29,805 balls).
TEST(Cutting, CostEstimateMatchesTheStep) {
  CutJob job3 = tiny_2d_job();
  job3.material = load_material("vosges-3d");
  job3.cutter.shape = "circular";
  job3.fidelity = "quick";
  for (const CutJob& job : {tiny_2d_job(), job3}) {
    const Specimen s = cut_specimen(job);
    SimulationParams p = simulation_params(plan_cut_block(job).material);
    p.domain_lo = s.box_lo;
    p.domain_hi = s.box_hi;
    p.threads = 1;
    double real = 0.0;
    if (job.material.dim == 3) {
      Simulation<Space3D> sim(p);
      sim.load_specimen(s);
      sim.step();
      real = sim.dt();
    } else {
      Simulation<Plane2D> sim(p);
      sim.load_specimen(s);
      sim.step();
      real = sim.dt();
    }
    EXPECT_NEAR(estimate_cut_cost(job).dt / real, 1.0, 0.3)
        << job.material.dim << "D: " << estimate_cut_cost(job).dt << " vs " << real;
  }
}

// The mud on the cutter's back behind the pile (cutter_mud "pile") is a sensor, not a
// load: the cut is the same, and Ft is the contact Ft plus the lamp's x-load on the grains
// wholly above the initial surface, sample by sample (docs/cutting-experiments.md, E12).
TEST(Cutting, PileMudOnTheCutterGivesBackThePilesPushAndChangesNothingElse) {
  CutJob job = tiny_2d_job();
  job.confinement = 20e6;
  job.confinement_loads = "touching";  // the lamp that loads the pile (the default does not)
  const CutResult contact = run_cut(job);
  job.cutter_mud = "pile";
  const CutResult balanced = run_cut(job);
  const Table& a = contact.passes.at(0).signals;
  const Table& b = balanced.passes.at(0).signals;
  const auto& pile = a.col("pile_confinement_fx").values;
  ASSERT_EQ(a.col("ft").values.size(), b.col("ft").values.size());
  double pushed = 0.0;
  for (std::size_t i = 0; i < pile.size(); ++i) {
    const double ft = a.col("ft").values[i];
    EXPECT_EQ(a.col("fn").values[i], b.col("fn").values[i]);
    EXPECT_EQ(pile[i], b.col("pile_confinement_fx").values[i]);
    EXPECT_NEAR(b.col("ft").values[i], ft + pile[i], 1e-9 * (1.0 + std::abs(ft)));
    EXPECT_NEAR(b.col("fx_mud").values[i], -pile[i], 1e-9 * (1.0 + std::abs(pile[i])));
    pushed += pile[i];
  }
  // Under 20 MPa the lamp does push a pile into the face (toward -x).
  EXPECT_LT(pushed, 0.0);
  EXPECT_LT(balanced.passes.at(0).metrics.ft_mean, contact.passes.at(0).metrics.ft_mean);
}

// The pile the mud flows through, by hand: a grain of radius 0.2 mm at the surface
// z = 10 mm is in the pile once its bottom clears the surface (z > 10.2 mm), or by its
// centre once the centre does (z > 10 mm); so every grain of the first is in the second.
TEST(Cutting, ThePileIsCountedByTheGrainsBottomOrByItsCentre) {
  const double s = 10e-3, r = 0.2e-3;
  EXPECT_FALSE(in_debris_pile(s - 0.1 * r, r, s, false));
  EXPECT_FALSE(in_debris_pile(s - 0.1 * r, r, s, true));
  EXPECT_FALSE(in_debris_pile(s + 0.5 * r, r, s, false));
  EXPECT_TRUE(in_debris_pile(s + 0.5 * r, r, s, true));
  EXPECT_TRUE(in_debris_pile(s + 1.5 * r, r, s, false));
  EXPECT_TRUE(in_debris_pile(s + 1.5 * r, r, s, true));
  for (int k = -40; k <= 40; ++k) {
    const double z = s + k * 0.05 * r;
    if (in_debris_pile(z, r, s, false)) {
      EXPECT_TRUE(in_debris_pile(z, r, s, true)) << k;
    }
  }
  EXPECT_TRUE(is_confinement_loads("permeable-pile-centres"));
  // A pile edge raises the centres rule's boundary by its height, not by the grain's size;
  // the bottom rule ignores it.
  const double edge = 0.5e-3;
  EXPECT_FALSE(in_debris_pile(s + 0.4e-3, r, s, true, edge));
  EXPECT_TRUE(in_debris_pile(s + 0.6e-3, r, s, true, edge));
  EXPECT_FALSE(in_debris_pile(s + 0.6e-3, 3.0 * r, s, true, edge + 0.2e-3));
  EXPECT_TRUE(in_debris_pile(s + 0.6e-3, 3.0 * r, s, true, edge));
  EXPECT_EQ(in_debris_pile(s + 1.5 * r, r, s, false, edge),
            in_debris_pile(s + 1.5 * r, r, s, false));
}

// The pile is counted from the rock the pass cuts: over an earlier rectangular pass's
// groove (1 mm deep, 10 mm wide, centred at y = 2 mm) from its floor, up to the cut's end
// (20 mm); beside the groove and beyond the cut's end from the block's top. A grain
// resting 0.5 mm above the floor is then debris, which from the top it was not.
TEST(Cutting, ThePileIsCountedFromTheRockThePassCuts) {
  const double top = 8e-3, end = 20e-3, r = 0.2e-3;
  CutterParams rect;
  rect.shape = "rectangular";
  rect.thickness = 10e-3;
  const RockProfile groove = RockProfile::with_groove(top, rect, 1e-3, 2e-3);
  EXPECT_NEAR(debris_surface_at(groove, 10e-3, 2e-3, end, top), 7e-3, 1e-15);
  EXPECT_NEAR(debris_surface_at(groove, 10e-3, 6.9e-3, end, top), 7e-3, 1e-15);
  EXPECT_EQ(debris_surface_at(groove, 10e-3, 7.1e-3, end, top), top);  // beside it
  EXPECT_EQ(debris_surface_at(groove, 21e-3, 2e-3, end, top), top);    // beyond the end
  const RockProfile flat = RockProfile::flat(top);
  EXPECT_EQ(debris_surface_at(flat, 10e-3, 2e-3, end, top), top);  // a first pass
  const double z = 7.5e-3;
  EXPECT_TRUE(in_debris_pile(z, r, debris_surface_at(groove, 10e-3, 2e-3, end, top), false));
  EXPECT_FALSE(in_debris_pile(z, r, debris_surface_at(flat, 10e-3, 2e-3, end, top), false));
}

// A pile edge belongs to the centres rule and to the block: it is refused with the other
// rules and at or above the block's height.
TEST(Cutting, APileEdgeIsRefusedOutsideTheCentresRuleAndTheBlock) {
  CutJob job = tiny_2d_job();
  job.pile_edge = 0.5e-3;
  EXPECT_THROW(validate_job(job), std::invalid_argument);
  job.confinement_loads = "permeable-pile-centres";
  EXPECT_NO_THROW(validate_job(job));
  job.pile_edge = 1.0;
  EXPECT_THROW(validate_job(job), std::invalid_argument);
  job.pile_edge = -1e-4;
  EXPECT_THROW(validate_job(job), std::invalid_argument);
}

// The card's fitted edge (Material::pile_edge) is the centres rule's when the job sets
// none; the job's own wins, and the other rules have no edge to take.
TEST(Cutting, TheCardsPileEdgeServesTheCentresRuleWhenTheJobSetsNone) {
  CutJob job = tiny_2d_job();
  job.material.pile_edge = 1.0e-3;
  EXPECT_EQ(effective_pile_edge(job), 0.0);  // the default rule, permeable-pile
  EXPECT_NO_THROW(validate_job(job));
  job.confinement_loads = "permeable-pile-centres";
  EXPECT_EQ(effective_pile_edge(job), 1.0e-3);
  job.pile_edge = 0.5e-3;
  EXPECT_EQ(effective_pile_edge(job), 0.5e-3);
  job.pile_edge = 0.0;
  job.material.pile_edge = 1.0;  // above the block: refused, like the job's own
  EXPECT_THROW(validate_job(job), std::invalid_argument);
}

// The early stop on precision: a loose target stops the tiny cut before the end of its
// block, at the first sample whose record (read as the metrics read it: inside the block,
// 2D-smoothed) passes precision_stop (tests/test_cut_signal.cpp replays that); the forces
// up to there are the whole cut's, and the same stop comes on 1 and 2 threads.
TEST(Cutting, APassStopsWhenItsAnswerIsKnownTheSameOnAnyThreadCount) {
  CutJob job = tiny_2d_job();  // a longer cut under pressure, which finds a steady stretch
  job.confinement = 10e6;
  job.block_length = 40e-3;
  job.cut_length = 25e-3;
  const CutResult whole_cut = run_cut(job);
  const PassResult& whole = whole_cut.passes.at(0);
  EXPECT_EQ(whole.stopped_by, "end of block");
  job.precision = PrecisionTarget{30.0, 2e-3};
  job.threads = 1;
  const CutResult one = run_cut(job);
  job.threads = 2;
  const CutResult two = run_cut(job);
  const PassResult& p = one.passes.at(0);
  ASSERT_EQ(p.stopped_by, "precision") << p.stop_note;
  EXPECT_EQ(p.stop_note, "precision reached");
  EXPECT_LT(p.cut_to, whole.cut_to - 1e-3);
  EXPECT_LE(p.metrics.precision.e_pct, 30.0);
  EXPECT_LE(p.metrics.precision.m_pct, 30.0);
  EXPECT_GE(p.window.x_end - p.window.x_begin, 2e-3);
  EXPECT_LT(p.steps, whole.steps);
  const std::vector<double>& ft = p.signals.col("ft").values;
  const std::vector<double>& ft_whole = whole.signals.col("ft").values;
  ASSERT_LT(ft.size(), ft_whole.size());
  for (std::size_t i = 0; i < ft.size(); ++i) ASSERT_EQ(ft[i], ft_whole[i]) << "sample " << i;
  EXPECT_EQ(two.passes.at(0).stopped_by, "precision");
  EXPECT_EQ(two.passes.at(0).signals.col("ft").values, ft);
  EXPECT_EQ(two.passes.at(0).metrics.e, p.metrics.e);
}

// A timing run: the cutting phase switches thread counts every kThreadSwitchSteps steps
// (the lamp's arena with them) and times each, and no number of the cut moves.
TEST(Cutting, AlternatingThreadCountsTimesEachAndChangesNoNumber) {
  CutJob job = tiny_2d_job();
  job.confinement = 10e6;  // the lamp runs between the steps, on the cut's threads
  job.threads = 1;
  const CutResult plain = run_cut(job);
  job.alternate_threads = {1, 2};
  const CutResult alternated = run_cut(job);
  const PassResult& a = alternated.passes.at(0);
  const PassResult& p = plain.passes.at(0);
  EXPECT_TRUE(p.thread_timing.empty());
  EXPECT_EQ(a.signals.col("ft").values, p.signals.col("ft").values);
  EXPECT_EQ(a.signals.col("fn").values, p.signals.col("fn").values);
  EXPECT_EQ(a.metrics.e, p.metrics.e);
  ASSERT_GT(p.steps, 2 * kThreadSwitchSteps);  // each count has a turn at least
  ASSERT_EQ(a.thread_timing.size(), 2u);
  EXPECT_EQ(a.thread_timing[0].threads, 1);
  EXPECT_EQ(a.thread_timing[1].threads, 2);
  // Turns of kThreadSwitchSteps from the pass's first step: the first count's share is
  // ceil(turns / 2) of them, the last one cut short.
  const std::int64_t turns = (a.steps + kThreadSwitchSteps - 1) / kThreadSwitchSteps;
  const std::int64_t second = (turns / 2) * kThreadSwitchSteps -
                              (turns % 2 == 0 ? turns * kThreadSwitchSteps - a.steps : 0);
  EXPECT_EQ(a.thread_timing[1].steps, second);
  EXPECT_EQ(a.thread_timing[0].steps + a.thread_timing[1].steps, a.steps);
  for (const ThreadTiming& t : a.thread_timing) EXPECT_GT(t.wall_s, 0.0);
  job.alternate_threads = {1, 0};
  EXPECT_THROW(validate_job(job), std::invalid_argument);
}

TEST(Cutting, RefusesJobsThatMakeNoSense) {
  CutJob job = tiny_2d_job();
  job.passes = {CutPass{5e-3, 0.0}};  // test block is 8 mm high
  EXPECT_THROW(validate_job(job), std::invalid_argument);
  job = tiny_2d_job();
  job.fidelity = "extreme";
  EXPECT_THROW(validate_job(job), std::invalid_argument);
  job = tiny_2d_job();
  job.cutter.shape = "hexagonal";
  EXPECT_THROW(validate_job(job), std::invalid_argument);
  CutJob job3 = tiny_2d_job();
  job3.material = load_material("vosges-3d");
  job3.cutter.shape = "circular";
  job3.cutter.side_rake_deg = 90.0;
  EXPECT_THROW(validate_job(job3), std::invalid_argument);
  job3.cutter.side_rake_deg = 0.0;
  job3.cutter.shape = "polyline2d";  // a 2D cutter on a 3D job
  EXPECT_THROW(validate_job(job3), std::invalid_argument);
  job = tiny_2d_job();
  job.cutter_mud = "everywhere";
  EXPECT_THROW(validate_job(job), std::invalid_argument);
  job = tiny_2d_job();
  job.confinement_loads = "everywhere";
  EXPECT_THROW(validate_job(job), std::invalid_argument);
  try {
    job = tiny_2d_job();
    job.passes = {CutPass{9e-3, 0.0}};
    validate_job(job);
    FAIL() << "a DOC above the block was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("doc"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rockcut

namespace rockcut {
namespace {

// Debris that leaves the scene is frozen and drops out of every contact: a cutter or
// ball passing there later must not meet an immovable obstacle.
TEST(Cutting, EscapedDebrisIsFrozenAndTouchesNothing) {
  SimulationParams p;
  p.freeze_escaped = true;
  p.domain_lo = Vec3::Zero();
  p.domain_hi = Vec3::Constant(1e-2);
  p.local_damping = 0.0;
  Simulation<Space3D> sim(p);
  sim.add_particle(Vec3(5e-3, 5e-3, 5e-3), 1e-3);
  sim.particles().v[0] = Vec3(0.0, 0.0, 100.0);  // leaves the 3 cm scene in 0.3 ms
  for (int s = 0; s < 200000 && sim.escaped() == 0; ++s) sim.step();
  ASSERT_EQ(sim.escaped(), 1u);
  const Vec3 parked = sim.particles().x[0];
  EXPECT_EQ(sim.particles().v[0], Vec3::Zero());
  // Widen the scene so that a second ball, overlapping the frozen one, is live there:
  // it must pass through, the frozen ball being in no contact list.
  sim.params().domain_hi = Vec3::Constant(1.0);
  sim.add_particle(parked + Vec3(0.0, 0.0, 1.5e-3), 1e-3);
  sim.run(20);
  EXPECT_EQ(sim.escaped(), 1u);
  EXPECT_TRUE(sim.contacts().empty());
  EXPECT_EQ(sim.particles().x[1], parked + Vec3(0.0, 0.0, 1.5e-3));  // no push from it
  EXPECT_EQ(sim.particles().x[0], parked);
}

}  // namespace
}  // namespace rockcut
