// Steps of the bonded kernel on the common benchmark specimen (shared/bench), with
// particle-steps per second as the counter. `rockcut bench` reports the same figure
// from the command line; this target is for comparing builds and profiling.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "core/engine/simulation.h"
#include "core/rock/benchmark.h"
#include "core/rock/material.h"

namespace {

void BM_BondedPackingSteps(benchmark::State& state) {
  const std::string path = ROCKCUT_BENCH_PACKING;
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("shared/bench/packing-20k.txt not found");
    return;
  }
  const rockcut::Material m = rockcut::load_material("vosges-3d");
  const rockcut::Specimen s = rockcut::read_packing(path, m);
  const int threads = static_cast<int>(state.range(0));
  double particle_steps = 0.0;
  for (auto _ : state) {
    const rockcut::BenchResult r = rockcut::run_bench(s, m, 200, threads, "packing-20k");
    state.SetIterationTime(r.wall_s);
    particle_steps += static_cast<double>(r.particles) * static_cast<double>(r.steps);
  }
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(particle_steps, benchmark::Counter::kIsRate);
}

BENCHMARK(BM_BondedPackingSteps)->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
