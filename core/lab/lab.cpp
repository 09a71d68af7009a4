#include "core/lab/lab.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "core/engine/simulation.h"
#include "core/rock/material.h"
#include "core/rock/specimen_generation.h"
#include "core/rock/specimen_io.h"

namespace rockcut {

double default_lab_size(int dim) { return dim == 3 ? 10.0e-3 : 15.0e-3; }
// 20 /s on the 10 mm cube and on the 15 mm square, the rates the cards are calibrated
// at; halving it moves the peak by 2 % (3D) and 5 % (2D), docs/lab.md.
double default_closing_speed(int dim) { return dim == 3 ? 0.2 : 0.3; }
double default_strain_rate(int dim, double size) { return default_closing_speed(dim) / size; }

namespace {

// Least-squares slope of y on x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  const double d = n * sxx - sx * sx;
  return d != 0.0 ? (n * sxy - sx * sy) / d : 0.0;
}

enum WallId { kBottom, kTop, kXMinus, kXPlus, kYMinus, kYPlus };

template <class Dim>
class LabTest {
 public:
  LabTest(const Material& m, const LabOptions& o, const Specimen& s)
      : m_(m), o_(o), sim_(make_params(m, o, s)) {
    sim_.load_specimen(s);
    const double kn = Dim::ball_normal_stiffness(m.contact_modulus, m.radius_max);
    const double kw = o.wall_stiffness_factor * kn;
    wall_kn_ = LinearContact::series(
        Dim::ball_normal_stiffness(m.contact_modulus, 0.5 * (m.radius_min + m.radius_max)), kw);
    WallSet& w = sim_.walls();
    auto plane = [&](const char* name, const Vec3& p, const Vec3& n) {
      const int id = w.add_wall(name, kw, 1.0, 0.0);
      w.add_plane(id, name, p, n);
    };
    plane("bottom", s.box_lo, Vec3::UnitZ());
    plane("top", s.box_hi, -Vec3::UnitZ());
    plane("x-", s.box_lo, Vec3::UnitX());
    plane("x+", s.box_hi, -Vec3::UnitX());
    if constexpr (Dim::kDim == 3) {
      plane("y-", s.box_lo, Vec3::UnitY());
      plane("y+", s.box_hi, -Vec3::UnitY());
    }
    nwalls_ = Dim::kDim == 3 ? 6 : 4;
    for (int i = 0; i < static_cast<int>(sim_.particles().size()); ++i)
      x0_.push_back(sim_.particles().x[static_cast<std::size_t>(i)]);
  }

  Simulation<Dim>& sim() { return sim_; }

  double position(int wall) const {
    const WallFace& f = sim_.walls().faces()[static_cast<std::size_t>(wall)];
    return f.a.dot(f.normal.cwiseAbs());
  }
  double height() const { return position(kTop) - position(kBottom); }
  double width(int axis) const {
    if (axis == 0) return position(kXPlus) - position(kXMinus);
    if constexpr (Dim::kDim == 3) return position(kYPlus) - position(kYMinus);
    return Plane2D::kThickness;
  }
  double area(int wall) const {
    if (wall == kBottom || wall == kTop) return width(0) * width(1);
    if (wall == kXMinus || wall == kXPlus) return height() * width(1);
    return height() * width(0);
  }
  // Stress on a wall, compression positive.
  double stress(int wall) const {
    const WallFace& f = sim_.walls().faces()[static_cast<std::size_t>(wall)];
    return -f.force.dot(f.normal) / area(wall);
  }

  // Moves a wall along its inward normal to bring its stress to `target`
  // (PFC's servo: the gain corrects `alpha` of the error per step).
  void servo(int wall, double target) {
    std::size_t touching = 0;
    for (const WallContact& wc : sim_.wall_contacts())
      if (wc.face == wall && wc.force.squaredNorm() > 0.0) ++touching;
    const double k = std::max<double>(1.0, static_cast<double>(touching)) * wall_kn_;
    const double gain = o_.servo_alpha * area(wall) / (k * sim_.dt());
    double v = gain * (target - stress(wall));
    const double vmax = 0.5;  // m/s: fast enough to seat, slow against the waves
    v = std::clamp(v, -vmax, vmax);
    Wall& w = sim_.walls().walls()[static_cast<std::size_t>(wall)];
    w.velocity = v * sim_.walls().faces()[static_cast<std::size_t>(wall)].normal;
  }

  bool seat(double target) {
    sim_.set_phase("seating");
    const std::int64_t max_steps = 200000;
    int calm = 0;
    for (std::int64_t s = 0; s < max_steps; ++s) {
      for (int w = 0; w < nwalls_; ++w) servo(w, target);
      sim_.step();
      if (s % 100 != 0) continue;
      bool ok = true;
      for (int w = 0; w < nwalls_; ++w)
        ok = ok && std::abs(stress(w) - target) <= o_.seating_tolerance * target;
      calm = ok ? calm + 1 : 0;
      if (calm >= 5) break;
    }
    for (int w = 0; w < nwalls_; ++w)
      sim_.walls().walls()[static_cast<std::size_t>(w)].velocity.setZero();
    return calm >= 5;
  }

  // Lateral strain (compression positive) from the balls' best-fit homogeneous
  // deformation, for tests without lateral walls.
  double particle_lateral_strain() const {
    const ParticleArrays& p = sim_.particles();
    double e = 0.0;
    const int axes = Dim::kDim == 3 ? 2 : 1;
    for (int a = 0; a < axes; ++a) {
      std::vector<double> x(p.size()), u(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) {
        x[i] = x0_[i][a];
        u[i] = p.x[i][a] - x0_[i][a];
      }
      e += -slope(x, u);
    }
    return e / axes;
  }

  LabResult run() {
    LabResult r;
    const auto t0 = std::chrono::steady_clock::now();
    const bool confined = o_.sigma3 > 0.0;
    r.test = confined ? "triaxial" : "ucs";
    r.sigma3 = o_.sigma3;
    if (confined) {
      if (!seat(o_.sigma3)) spdlog::warn("seating did not settle within tolerance; loading anyway");
    } else {
      for (int w = kXMinus; w < nwalls_; ++w)
        sim_.walls().walls()[static_cast<std::size_t>(w)].active = false;
    }
    r.cracks_tension_seating = sim_.cracks_of(BondMode::Tension);
    r.cracks_shear_seating = sim_.cracks_of(BondMode::Shear);

    sim_.set_phase("loading");
    const double h0 = height();
    const double w0[2] = {width(0), width(1)};
    const double a0 = width(0) * width(1);
    const double vp = 0.5 * o_.strain_rate * h0;
    sim_.walls().walls()[kBottom].velocity = Vec3(0, 0, vp);
    sim_.walls().walls()[kTop].velocity = Vec3(0, 0, -vp);
    for (int i = 0; i < static_cast<int>(sim_.particles().size()); ++i)
      x0_[static_cast<std::size_t>(i)] = sim_.particles().x[static_cast<std::size_t>(i)];

    std::vector<double> eps_a, sig_a, sig_d, sig_l, eps_l, eps_v, ct, cs, time;
    const std::int64_t expected =
        static_cast<std::int64_t>(o_.max_strain / (o_.strain_rate * sim_.dt()));
    const std::int64_t every = std::max<std::int64_t>(1, expected / 2000);
    double peak = 0.0, peak_strain = 0.0;
    std::string stop;
    for (std::int64_t s = 0;; ++s) {
      if (confined)
        for (int w = kXMinus; w < nwalls_; ++w) servo(w, o_.sigma3);
      sim_.step();
      if (s % every != 0) continue;
      const double ea = (h0 - height()) / h0;
      const double area_now = confined ? width(0) * width(1) : a0;
      const double sa =
          0.5 * (stress(kBottom) * area(kBottom) + stress(kTop) * area(kTop)) / area_now;
      double sl = 0.0, el = 0.0;
      if (confined) {
        for (int w = kXMinus; w < nwalls_; ++w) sl += stress(w);
        sl /= (nwalls_ - 2);
        el = Dim::kDim == 3 ? 0.5 * ((w0[0] - width(0)) / w0[0] + (w0[1] - width(1)) / w0[1])
                            : (w0[0] - width(0)) / w0[0];
      } else {
        el = particle_lateral_strain();
      }
      eps_a.push_back(ea);
      sig_a.push_back(sa);
      sig_d.push_back(sa - o_.sigma3);
      sig_l.push_back(sl);
      eps_l.push_back(el);
      eps_v.push_back(ea + (Dim::kDim == 3 ? 2.0 : 1.0) * el);
      ct.push_back(static_cast<double>(sim_.cracks_of(BondMode::Tension)));
      cs.push_back(static_cast<double>(sim_.cracks_of(BondMode::Shear)));
      time.push_back(sim_.time());
      if (sa > peak) {
        peak = sa;
        peak_strain = ea;
      }
      if (o_.on_progress && (eps_a.size() % 50 == 0)) o_.on_progress(ea, sa);
      const double dev_peak = peak - o_.sigma3;
      if (ea > peak_strain && dev_peak > 0.0 && sa - o_.sigma3 < o_.drop_fraction * dev_peak &&
          ea > 2.0 * every * o_.strain_rate * sim_.dt()) {
        stop = fmt::format("axial stress fell below {:.0f}% of its peak", 100.0 * o_.drop_fraction);
        r.behaviour = "brittle";
        break;
      }
      if (ea >= o_.max_strain) {
        stop = fmt::format("axial strain reached {:.3g}", o_.max_strain);
        r.behaviour = "ductile";
        break;
      }
    }
    r.termination = stop;
    r.peak_stress = peak;
    r.peak_deviatoric = peak - o_.sigma3;
    r.strain_at_peak = peak_strain;
    r.final_stress = sig_a.back();

    // Elastic constants from the pre-peak window 25-50 % of the peak deviator.
    std::vector<double> we, ws, wl;
    for (std::size_t k = 0; k < eps_a.size() && eps_a[k] <= peak_strain; ++k)
      if (sig_d[k] >= 0.25 * r.peak_deviatoric && sig_d[k] <= 0.5 * r.peak_deviatoric) {
        we.push_back(eps_a[k]);
        ws.push_back(sig_d[k]);
        wl.push_back(eps_l[k]);
      }
    if (we.size() >= 3) {
      r.young_modulus = slope(we, ws);
      r.poisson_ratio = -slope(we, wl);
    }
    r.cracks_tension = sim_.cracks_of(BondMode::Tension);
    r.cracks_shear = sim_.cracks_of(BondMode::Shear);
    r.particles = sim_.particles().size();
    r.bonds = sim_.bonds().size();
    r.size = o_.size;
    r.strain_rate = o_.strain_rate;
    r.dt = sim_.dt();
    r.steps = sim_.steps();
    r.threads = sim_.threads();
    auto mpa = [](std::vector<double> v) {
      for (double& x : v) x *= 1e-6;
      return v;
    };
    r.curve.columns = {{"axial_strain", "-", eps_a},
                       {"axial_stress", "MPa", mpa(sig_a)},
                       {"deviatoric_stress", "MPa", mpa(sig_d)},
                       {"lateral_stress", "MPa", mpa(sig_l)},
                       {"lateral_strain", "-", eps_l},
                       {"volumetric_strain", "-", eps_v},
                       {"cracks_tension", "-", ct},
                       {"cracks_shear", "-", cs},
                       {"time", "s", time}};
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

 private:
  static SimulationParams make_params(const Material& m, const LabOptions& o, const Specimen& s) {
    SimulationParams p = simulation_params(m);
    p.threads = o.threads;
    p.domain_lo = s.box_lo;
    p.domain_hi = s.box_hi;
    return p;
  }

  const Material& m_;
  LabOptions o_;
  Simulation<Dim> sim_;
  double wall_kn_ = 0.0;
  int nwalls_ = 6;
  std::vector<Vec3> x0_;
};

template <class Dim>
LabResult run_with(const Material& m, const LabOptions& o, const Specimen& s) {
  LabTest<Dim> t(m, o, s);
  return t.run();
}

}  // namespace

namespace {

SpecimenSpec lab_specimen_spec(const Material& m, const LabOptions& o) {
  // Whole micrometres, so a size given in mm (10 mm = 10 * 1e-3) is the same packing.
  const double size = std::round((o.size > 0.0 ? o.size : default_lab_size(m.dim)) * 1e6) / 1e6;
  SpecimenSpec spec;
  spec.dim = m.dim;
  spec.box_lo = Vec3::Zero();
  spec.box_hi = Vec3(size, m.dim == 3 ? size : 0.0, size);
  spec.seed = o.seed;
  return spec;
}

}  // namespace

std::string lab_specimen_key(const Material& m, const LabOptions& o) {
  return hash_key(lab_specimen_spec(m, o).fingerprint(m));
}

double estimate_lab_particles(const Material& m, const LabOptions& o) {
  const double size = o.size > 0.0 ? o.size : default_lab_size(m.dim);
  const double lo = m.radius_min, hi = m.radius_max;
  const bool k3 = m.dim == 3;
  // The mean ball volume (area) of the uniform radius distribution, the box filled to the
  // growth's target: the balls placed, before the floaters go.
  const double grain =
      k3 ? std::numbers::pi / 3.0 * (std::pow(hi, 4) - std::pow(lo, 4)) / (hi - lo)
         : std::numbers::pi / 3.0 * (std::pow(hi, 3) - std::pow(lo, 3)) / (hi - lo);
  return (k3 ? size * size * size : size * size) * (1.0 - m.porosity) / grain;
}

double estimate_lab_particle_steps(const Material& m, const LabOptions& o) {
  const double size = o.size > 0.0 ? o.size : default_lab_size(m.dim);
  const double rate = o.strain_rate > 0.0 ? o.strain_rate : default_strain_rate(m.dim, size);
  const double lo = m.radius_min;
  const bool k3 = m.dim == 3;
  const double particles = estimate_lab_particles(m, o);
  const double mass =
      m.density * (k3 ? 4.0 / 3.0 * std::numbers::pi * lo * lo * lo : std::numbers::pi * lo * lo);
  const double dt =
      0.4 * std::sqrt(mass / (k3 ? 4.0 * lo * m.contact_modulus : 2.0 * m.contact_modulus));
  // A brittle test stops after the peak (~1 % strain); a ductile one runs to max_strain.
  const double strain = o.sigma3 > 0.0 ? o.max_strain : 0.5 * o.max_strain;
  return particles * strain / rate / dt;
}

Specimen lab_specimen(const Material& m, const LabOptions& o, bool* was_cached) {
  const SpecimenSpec spec = lab_specimen_spec(m, o);
  return cached_or_generated(m, spec, o.threads,
                             o.cache_dir.empty() ? default_specimen_cache_dir() : o.cache_dir,
                             was_cached);
}

LabResult run_lab_test(const Material& m, const LabOptions& opts) {
  LabOptions o = opts;
  if (o.size <= 0.0) o.size = default_lab_size(m.dim);
  if (o.strain_rate <= 0.0) o.strain_rate = default_strain_rate(m.dim, o.size);
  if (o.sigma3 < 0.0) throw std::invalid_argument("confining stress must not be negative");
  const auto t0 = std::chrono::steady_clock::now();
  bool cached = false;
  const Specimen s = lab_specimen(m, o, &cached);
  LabResult r = m.dim == 3 ? run_with<Space3D>(m, o, s) : run_with<Plane2D>(m, o, s);
  r.porosity = s.porosity;
  r.specimen_key = s.key;
  r.specimen_cached = cached;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace rockcut
