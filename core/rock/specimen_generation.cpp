#include "core/rock/specimen_generation.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/base/data_paths.h"
#include "core/base/random.h"
#include "core/base/version.h"
#include "core/engine/simulation.h"
#include "core/rock/material.h"
#include "core/rock/specimen_io.h"

namespace rockcut {

// The packing is geometry: only what shapes it enters the key, so materials that
// differ in stiffness or cement (calibration iterations, say) share one packing. The
// packing version too: the packing is a DEM run, and a cached one from an older engine
// is not what this code builds (a fresh clone would get another specimen). And the
// build's numerics: a -march=native build's packing is its CPU's own, not the portable one.
std::string SpecimenSpec::fingerprint(const Material& m) const {
  std::string s = fmt::format(
      "packing-v3 physics={} dim={} lo={},{},{} hi={},{},{} seed={} seat={} rmin={} rmax={} "
      "porosity={} gap={} density={} packing_modulus={} numerics={}",
      kPackingVersion, dim, box_lo.x(), box_lo.y(), box_lo.z(), box_hi.x(), box_hi.y(), box_hi.z(),
      seed, m.seating_stress, m.radius_min, m.radius_max, m.porosity, m.bond_gap_tolerance,
      m.density, kPackingModulus, kNumerics);
  for (const SizeZone& z : zones)
    s += fmt::format(" zone={},{},{}", z.z_min, z.z_max, z.radius_multiplier);
  return s;
}

void install_bond_strengths(Specimen& s, const Material& m) {
  const bool resample = m.negative_draw == NegativeDrawRule::Resample;
  Rng rng(s.seed ^ 0x5bd1e995ULL);
  for (BondRecord& b : s.bonds) {
    b.radius = m.bond_radius_multiplier * std::min(s.radius[b.i], s.radius[b.j]);
    b.tensile_strength = draw_strength(rng, m.bond_tensile.mean, m.bond_tensile.std, resample);
    b.shear_strength = draw_strength(rng, m.bond_shear.mean, m.bond_shear.std, resample);
  }
  s.material_name = m.name;
}

// One uniform a draw, through the inverse CDF: each bond keeps its quantile whatever the
// card's mean and spread, so two cards differ bond by bond by their difference alone and
// a perturbed card is compared on the same specimen (common random numbers). Rejection
// sampling drew a varying number of normals a bond: one resample more and every later
// bond had another strength. Box-Muller's per-draw cost is gone too.
double draw_strength(Rng& rng, double mean, double std, bool resample_negative) {
  if (std <= 0.0) return mean;
  const boost::math::normal n(mean, std);
  double u = rng.uniform();  // [0, 1); 0 would be the quantile at -infinity
  while (u <= 0.0) u = rng.uniform();
  // Upper-tail probabilities, kept away from 0 and accurate in the tail.
  const double above = 1.0 - u;
  if (!resample_negative)
    return std::max(0.0, boost::math::quantile(boost::math::complement(n, above)));
  // The normal truncated at zero: the upper tail from 0 on, 1 - Phi(0), shared out by u.
  const double tail = boost::math::cdf(boost::math::complement(n, 0.0));
  return std::max(0.0, boost::math::quantile(boost::math::complement(n, above * tail)));
}

namespace {

template <class Dim>
void add_box_walls(Simulation<Dim>& sim, const Vec3& lo, const Vec3& hi, double stiffness) {
  WallSet& w = sim.walls();
  auto plane = [&](const char* name, const Vec3& p, const Vec3& n) {
    const int id = w.add_wall(name, stiffness, 1.0, 0.0);
    w.add_plane(id, name, p, n);
  };
  plane("bottom", lo, Vec3::UnitZ());
  plane("top", hi, -Vec3::UnitZ());
  plane("x-", lo, Vec3::UnitX());
  plane("x+", hi, -Vec3::UnitX());
  if constexpr (Dim::kDim == 3) {
    plane("y-", lo, Vec3::UnitY());
    plane("y+", hi, -Vec3::UnitY());
  }
}

// Random sequential placement without overlaps at the reduced start radii: an
// overlapping start would fling balls apart at hundreds of m/s.
template <class Dim>
class SequentialPlacement {
 public:
  SequentialPlacement(const Vec3& lo, const Vec3& hi, double cell) : lo_(lo), cell_(cell) {
    for (int a = 0; a < 3; ++a)
      dims_[a] = std::max(1, static_cast<int>((hi[a] - lo[a]) / cell) + 1);
    if constexpr (Dim::kDim == 2) dims_[1] = 1;
    cells_.resize(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2]);
  }
  Vec3 place(Rng& rng, const Vec3& zlo, const Vec3& zhi, double r) {
    // Random sequential placement. A large ball drawn late in a zone can find few free
    // spots among the small ones already there; it keeps trying rather than being put
    // down overlapping (an overlap at the start of the growth blows the packing up).
    // Balls that find room within the first 200 tries draw exactly as before.
    Vec3 x;
    bool ok = false;
    for (int attempt = 0; attempt < kMaxAttempts && !ok; ++attempt) {
      for (int a = 0; a < 3; ++a) {
        const double margin = std::min(r, 0.5 * (zhi[a] - zlo[a]));
        x[a] = rng.uniform(zlo[a] + margin, zhi[a] - margin);
      }
      if constexpr (Dim::kDim == 2) x.y() = 0.0;
      ok = free(x, r);
    }
    if (!ok)
      throw std::runtime_error(fmt::format(
          "specimen generation: no room for a ball of radius {:.3g} mm between z = {:.3g} and "
          "{:.3g} mm after {} random tries",
          r * 1e3, zlo.z() * 1e3, zhi.z() * 1e3, kMaxAttempts));
    cells_[index(x)].push_back({x, r});
    return x;
  }

 private:
  static constexpr int kMaxAttempts = 1'000'000;
  int coord(const Vec3& x, int a) const {
    return std::clamp(static_cast<int>((x[a] - lo_[a]) / cell_), 0, dims_[a] - 1);
  }
  std::size_t index(const Vec3& x) const {
    return (static_cast<std::size_t>(coord(x, 2)) * dims_[1] + coord(x, 1)) * dims_[0] +
           coord(x, 0);
  }
  bool free(const Vec3& x, double r) const {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int c[3] = {coord(x, 0) + dx, coord(x, 1) + dy, coord(x, 2) + dz};
          if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] >= dims_[0] || c[1] >= dims_[1] ||
              c[2] >= dims_[2])
            continue;
          for (const auto& [y, ry] :
               cells_[(static_cast<std::size_t>(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0]])
            if ((y - x).squaredNorm() < (r + ry) * (r + ry)) return false;
        }
    return true;
  }
  Vec3 lo_;
  double cell_;
  int dims_[3];
  std::vector<std::vector<std::pair<Vec3, double>>> cells_;
};

template <class Dim>
double mean_stress(const Simulation<Dim>& sim, double volume) {
  const Eigen::Matrix3d s = sim.contact_stress(volume);
  return Dim::kDim == 3 ? s.trace() / 3.0 : (s(0, 0) + s(2, 2)) / 2.0;
}

// Cycles until the assembly is at rest (or the step budget is spent).
template <class Dim>
std::int64_t settle(Simulation<Dim>& sim, double ratio, std::int64_t min_steps,
                    std::int64_t max_steps) {
  std::int64_t done = 0;
  while (done < max_steps) {
    sim.run(100);
    done += 100;
    if (done >= min_steps && sim.unbalanced_force_ratio() < ratio) break;
  }
  return done;
}

// Contacts for floater removal: pairs within the bond gap tolerance count, since
// those are the pairs that will be bonded, and so do the box walls (as in PFC): a
// ball seated on a wall is held, and without it the boundary layer cascades out.
template <class Dim>
std::vector<int> near_contact_numbers(const Simulation<Dim>& sim, double tolerance) {
  const ParticleArrays& p = sim.particles();
  std::vector<int> z(p.size(), 0);
  for (const ContactPair& c : sim.contacts()) {
    const double gap = (p.x[c.j] - p.x[c.i]).norm() - p.radius[c.i] - p.radius[c.j];
    if (gap <= tolerance) {
      ++z[c.i];
      ++z[c.j];
    }
  }
  for (const WallContact& wc : sim.wall_contacts()) {
    const WallFace& f = sim.walls().faces()[static_cast<std::size_t>(wc.face)];
    if (face_distance(f, p.x[wc.particle]).distance - p.radius[wc.particle] <= tolerance)
      ++z[wc.particle];
  }
  return z;
}

template <class Dim>
double total_ball_volume(const Simulation<Dim>& sim) {
  double v = 0.0;
  for (double r : sim.particles().radius) v += Dim::ball_volume(r);
  return v;
}

// Balls start at this fraction of their radii and grow into place.
constexpr double kStartFraction = 0.55;

// Balls placed at kStartFraction of their radii, zone by zone: radii drawn until the
// zone's solid volume is reached, then scaled exactly onto it. Returns the full radii.
template <class Dim>
std::vector<double> place_balls(Simulation<Dim>& sim, const Material& m,
                                const std::vector<SizeZone>& zones, const Vec3& lo, const Vec3& hi,
                                Rng& rng) {
  double rmax_all = 0.0;
  for (const SizeZone& z : zones) rmax_all = std::max(rmax_all, m.radius_max * z.radius_multiplier);
  SequentialPlacement<Dim> placement(lo, hi, 2.0 * rmax_all * kStartFraction * 1.05);
  std::vector<double> final_radius;
  for (std::size_t zi = 0; zi < zones.size(); ++zi) {
    const SizeZone& z = zones[zi];
    Vec3 zlo = lo, zhi = hi;
    zlo.z() = std::max(lo.z(), z.z_min);
    zhi.z() = std::min(hi.z(), z.z_max);
    const double target = (1.0 - m.porosity) * Dim::box_volume(zlo, zhi);
    const double rmin = m.radius_min * z.radius_multiplier;
    const double rmax = m.radius_max * z.radius_multiplier;
    std::vector<double> radii;
    double vol = 0.0;
    while (vol < target) {
      const double r = rng.uniform(rmin, rmax);
      radii.push_back(r);
      vol += Dim::ball_volume(r);
    }
    const double scale = std::pow(target / vol, 1.0 / Dim::kDim);
    for (double& r : radii) {
      r *= scale;
      const Vec3 x = placement.place(rng, zlo, zhi, r * kStartFraction);
      sim.add_particle(x, r * kStartFraction, static_cast<int>(zi));
      final_radius.push_back(r);
    }
  }
  return final_radius;
}

// The balls grown to their full radii in kStages stages, settling after each; returns the
// steps.
template <class Dim>
std::int64_t grow_balls(Simulation<Dim>& sim, const std::vector<double>& final_radius) {
  sim.set_phase("generation");
  std::int64_t steps = 0;
  constexpr int kStages = 10;
  for (int s = 1; s <= kStages; ++s) {
    const double f = kStartFraction + (1.0 - kStartFraction) * s / kStages;
    for (std::uint32_t i = 0; i < sim.particles().size(); ++i)
      sim.set_radius(i, final_radius[i] * f);
    steps += settle(sim, 1e-2, 200, 600);
  }
  steps += settle(sim, 5e-3, 500, 20000);
  return steps;
}

// Seating: all radii scaled until the mean stress is the small isotropic stress wanted
// before bonding (overlaps locked in by bonds would pre-stress the rock). Returns the mean
// stress reached and adds the steps.
template <class Dim>
double seat_balls(Simulation<Dim>& sim, double box_volume, double seating_stress,
                  std::int64_t& steps) {
  double sigma = mean_stress(sim, box_volume);
  spdlog::debug("after growth ({} steps): mean stress {:.4g} Pa, unbalanced {:.3g}", steps, sigma,
                sim.unbalanced_force_ratio());
  // Secant steps on the radius scale (sigma grows monotonically with it); a fixed
  // small step while there is no slope to use (a loose packing carries no stress).
  double scale = 1.0, prev_scale = 1.0, prev_sigma = sigma;
  for (int it = 0; it < 60 && std::abs(sigma - seating_stress) > 0.2 * seating_stress; ++it) {
    const double slope = scale != prev_scale ? (sigma - prev_sigma) / (scale - prev_scale) : 0.0;
    double change = slope > 0.0 ? (seating_stress - sigma) / slope / scale
                                : (sigma < seating_stress ? 2e-3 : -2e-3);
    change = std::clamp(change, -0.01, 0.005);
    prev_scale = scale;
    prev_sigma = sigma;
    scale *= 1.0 + change;
    sim.scale_radii(1.0 + change);
    steps += settle(sim, 5e-3, 300, 5000);
    sigma = mean_stress(sim, box_volume);
    spdlog::debug("seating iteration {}: radii x{:.6f}, mean stress {:.4g} Pa, porosity {:.4f}", it,
                  1.0 + change, sigma, 1.0 - total_ball_volume(sim) / box_volume);
  }
  return sigma;
}

// Floaters: too few contacts to carry load; removing one may orphan another. Returns how
// many were removed.
template <class Dim>
std::size_t remove_floaters(Simulation<Dim>& sim, const Material& m) {
  const int min_contacts = Dim::kDim == 3 ? 3 : 2;
  std::size_t floaters = 0;
  for (int pass = 0; pass < 10; ++pass) {
    sim.request_rebuild();
    sim.run(1);
    const std::vector<int> z = near_contact_numbers(sim, m.bond_gap_tolerance);
    std::vector<char> remove(z.size(), 0);
    std::size_t count = 0;
    for (std::size_t i = 0; i < z.size(); ++i)
      if (z[i] < min_contacts) {
        remove[i] = 1;
        ++count;
      }
    if (count == 0) break;
    floaters += count;
    sim.remove_particles(remove);
  }
  sim.request_rebuild();
  sim.run(1);
  return floaters;
}

// The specimen of the settled balls, bonds on every pair closer than the gap tolerance in
// (i, j) order so the strength draws are reproducible.
template <class Dim>
Specimen bonded_specimen(const Simulation<Dim>& sim, const Material& m, const SpecimenSpec& spec,
                         const Vec3& lo, const Vec3& hi, double box_volume) {
  Specimen out;
  out.dim = Dim::kDim;
  out.box_lo = lo;
  out.box_hi = hi;
  out.position = sim.particles().x;
  out.radius = sim.particles().radius;
  out.zone = sim.particles().zone;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (const ContactPair& c : sim.contacts()) {
    const double gap =
        (out.position[c.j] - out.position[c.i]).norm() - out.radius[c.i] - out.radius[c.j];
    if (gap <= m.bond_gap_tolerance) pairs.emplace_back(c.i, c.j);
  }
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [i, j] : pairs) {
    BondRecord b;
    b.i = i;
    b.j = j;
    out.bonds.push_back(b);
  }
  out.seed = spec.seed;
  install_bond_strengths(out, m);
  double vol = 0.0;
  for (double r : out.radius) vol += Dim::ball_volume(r);
  out.porosity = 1.0 - vol / box_volume;
  out.key = hash_key(spec.fingerprint(m));
  return out;
}

template <class Dim>
Specimen generate(const Material& m, const SpecimenSpec& spec, int threads,
                  GenerationReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  if (spec.dim != Dim::kDim || m.dim != Dim::kDim)
    throw std::invalid_argument("specimen, material and engine dimensions differ");
  Vec3 lo = spec.box_lo, hi = spec.box_hi;
  if constexpr (Dim::kDim == 2) {
    lo.y() = -0.5 * Plane2D::kThickness;
    hi.y() = 0.5 * Plane2D::kThickness;
  }
  const double box_volume = Dim::box_volume(lo, hi);
  if (!(box_volume > 0.0)) throw std::invalid_argument("specimen box has no volume");
  std::vector<SizeZone> zones = spec.zones;
  if (zones.empty()) zones.push_back({lo.z(), hi.z(), 1.0});

  Rng rng(spec.seed);
  SimulationParams params = simulation_params(m);
  params.contact_modulus = kPackingModulus;
  params.threads = threads;
  params.friction = 0.0;  // frictionless packing reaches the target density
  // A settling packing has no grains thrown about worth reaching for, and without it the
  // packings (and the cards calibrated on them) are those of kPackingVersion.
  params.mover_lookahead_steps = 0.0;
  params.local_damping = 0.7;
  params.domain_lo = lo;
  params.domain_hi = hi;
  Simulation<Dim> sim(params);

  const std::vector<double> final_radius = place_balls(sim, m, zones, lo, hi, rng);
  const double ball_kn = Dim::ball_normal_stiffness(kPackingModulus, m.radius_max);
  add_box_walls(sim, lo, hi, 10.0 * ball_kn);

  std::int64_t steps = grow_balls(sim, final_radius);
  const double porosity_after_growth = 1.0 - total_ball_volume(sim) / box_volume;

  const double sigma = seat_balls(sim, box_volume, m.seating_stress, steps);

  const std::size_t floaters = remove_floaters(sim, m);
  Specimen out = bonded_specimen(sim, m, spec, lo, hi, box_volume);
  if (report) {
    report->balls = out.size();
    report->floaters_removed = floaters;
    report->bonds = out.bonds.size();
    report->porosity_target = m.porosity;
    report->porosity_after_growth = porosity_after_growth;
    report->porosity = out.porosity;
    report->seating_stress = sigma;
    report->steps = steps;
    report->wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  spdlog::debug("specimen {}: {} balls, {} bonds, porosity {:.4f} (target {:.4f}), {} floaters",
                out.key, out.size(), out.bonds.size(), out.porosity, m.porosity, floaters);
  return out;
}

}  // namespace

Specimen generate_specimen(const Material& m, const SpecimenSpec& spec, int threads,
                           GenerationReport* report) {
  if (spec.dim == 3) return generate<Space3D>(m, spec, threads, report);
  if (spec.dim == 2) return generate<Plane2D>(m, spec, threads, report);
  throw std::invalid_argument(fmt::format("specimen dimension must be 2 or 3, not {}", spec.dim));
}

std::string default_specimen_cache_dir() {
  if (const char* env = std::getenv("ROCKCUT_CACHE_DIR"); env && *env) return env;
  return results_dir() + "/specimens";
}

// One core's seconds to build a specimen of N placed balls (the growth's count, before
// the floaters go): 28 s at 4,000, growing as N^1.5 (a bigger packing takes more steps to
// settle, each dearer). Two points, AMD EPYC, 2026-12-21: E18's 12 standard-profile blocks
// (~3,100 and ~5,100 balls; the study's slot time less its jobs' own, 335 core-s) and the
// thesis block (34,006 balls; 408 s on 2 threads, taken as 1.7 cores' worth).
constexpr double kGenerationSecondsAt4000 = 28.0;

bool specimen_in_cache(const std::string& cache_dir, const std::string& key) {
  std::error_code ec;
  return std::filesystem::exists(specimen_cache_path(cache_dir, key), ec);
}

double estimate_generation_seconds(double particles) {
  return kGenerationSecondsAt4000 * std::pow(std::max(particles, 0.0) / 4000.0, 1.5);
}

Specimen cached_or_generated(const Material& m, const SpecimenSpec& spec, int threads,
                             const std::string& cache_dir, bool* was_cached) {
  bool built = false;
  Specimen s = cached_specimen(cache_dir, hash_key(spec.fingerprint(m)), [&] {
    built = true;
    return generate_specimen(m, spec, threads);
  });
  if (was_cached) *was_cached = !built;
  install_bond_strengths(s, m);
  return s;
}

}  // namespace rockcut
