// Throughput of the bonded kernel: particle-steps per second on a static bonded
// specimen, timing the steps only (set-up excluded).
#pragma once

#include <cstdint>
#include <string>

#include "core/engine/specimen.h"
#include "core/rock/material.h"

namespace rockcut {

struct BenchResult {
  std::string specimen;
  int dim = 3;
  std::size_t particles = 0, bonds = 0, contacts = 0;
  std::int64_t steps = 0;
  std::int64_t rebuilds = 0;
  int threads = 0;
  double wall_s = 0.0;
  double particle_steps_per_s = 0.0;
  double bytes_per_step = 0.0;  // estimated memory traffic of one step
  // One neighbour rebuild (cells, lists, wall candidates, time step), timed apart from
  // the steps: a cut that throws grains off rebuilds every few tens of steps.
  double rebuild_s = 0.0;
  // The median step that did not rebuild: the step kernel alone, and what to compare
  // between two builds on a machine whose speed drifts (a step is milliseconds, a
  // burst of noise rarely covers half of them).
  double quiet_step_s = 0.0;
};

// The common benchmark specimen (shared/bench): "x y z r" lines in metres.
// Every overlapping pair (gap <= 0) is bonded; two rigid platens close the cell.
Specimen read_packing(const std::string& path, const Material& m);

BenchResult run_bench(const Specimen& s, const Material& m, std::int64_t steps, int threads,
                      const std::string& label);

}  // namespace rockcut
