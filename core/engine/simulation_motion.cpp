// Simulation, the law of motion: the automatic time step, the integration with local
// damping, and the end of a step (escaped and broken balls, blow-up checks).
#include <fmt/format.h>
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <mutex>
#include <numeric>
#include <type_traits>

#include "core/engine/bond_lanes.h"
#include "core/engine/lane_transpose.h"
#include "core/engine/simulation.h"
#include "core/engine/simulation_internal.h"

namespace rockcut {

template <class Dim>
void Simulation<Dim>::update_timestep() {
  const std::size_t n = p_.size();
  std::vector<double> kt(n, 0.0), kr(n, 0.0);
  for (const BondedPair& b : bonds_) {
    const bool intact = b.mode == BondMode::Intact;
    const ParallelBond law = bond_law(b);
    const LinearContact contact = ball_contact(b.i, b.j);
    const double k = contact.kn + (intact ? law.kn_area : 0.0);
    const double r = contact.ks + (intact ? law.ks_area : 0.0);
    // Each pair counts with its stiffest direction, as kn (not kn + ks) does for the
    // translation: a bond bends about the axes across its normal and twists about the
    // normal, so it stiffens any one axis of rotation by the larger of the two only.
    const double rot = intact ? std::max(law.kn_inertia, law.ks_polar) : 0.0;
    kt[b.i] += k;
    kt[b.j] += k;
    kr[b.i] += r * p_.radius[b.i] * p_.radius[b.i] + rot;
    kr[b.j] += r * p_.radius[b.j] * p_.radius[b.j] + rot;
  }
  for (const ContactPair& c : contacts_) {
    // A fast ball's pairs beyond the skin (add_fast_ball_pairs) are no nearer contact
    // than the pairs never listed: they do not stiffen it. Only a fast ball has them.
    if (reach_extra_[c.i] > 0.0 || reach_extra_[c.j] > 0.0) {
      const double cut = p_.radius[c.i] + p_.radius[c.j] + skin_;
      if ((x_at_build_[c.j] - x_at_build_[c.i]).squaredNorm() >= cut * cut) continue;
    }
    const LinearContact contact = ball_contact(c.i, c.j);
    kt[c.i] += contact.kn;
    kt[c.j] += contact.kn;
    kr[c.i] += contact.ks * p_.radius[c.i] * p_.radius[c.i];
    kr[c.j] += contact.ks * p_.radius[c.j] * p_.radius[c.j];
  }
  // One contact per ball and wall, however many of its faces are near.
  bool counted = false;  // this run of one ball's faces on one wall
  for (std::size_t e = 0; e < wall_contacts_.size(); ++e) {
    const WallContact& wc = wall_contacts_[e];
    const int wall = wall_of(wc);
    if (e == 0 || wall_contacts_[e - 1].particle != wc.particle ||
        wall_of(wall_contacts_[e - 1]) != wall)
      counted = false;
    if (counted) continue;
    if (reach_extra_[wc.particle] > 0.0) {  // as for the ball pairs: within the skin only
      const WallFace& f = walls_.faces()[static_cast<std::size_t>(wc.face)];
      const double reach = p_.radius[wc.particle] + skin_;
      if (!wall_candidate(f, face_distance(f, x_at_build_[wc.particle]), reach)) continue;
    }
    counted = true;
    const Wall& w = walls_.walls()[static_cast<std::size_t>(wall)];
    const double kn = LinearContact::series(p_.kn_ball[wc.particle], w.normal_stiffness);
    kt[wc.particle] += kn;
    kr[wc.particle] += kn / w.kn_ks * p_.radius[wc.particle] * p_.radius[wc.particle];
  }
  double best = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < n; ++i) {
    if (kt[i] > 0.0) best = std::min(best, std::sqrt(p_.mass[i] / kt[i]));
    if (kr[i] > 0.0) best = std::min(best, std::sqrt(1.0 / (p_.inv_inertia[i] * kr[i])));
  }
  if (best == std::numeric_limits<double>::max()) {
    // No neighbours at all: use a lone ball against one stiff partner.
    for (std::size_t i = 0; i < n; ++i)
      best = std::min(best, std::sqrt(p_.mass[i] / p_.kn_ball[i]));
  }
  if (n > 0) dt_ = params_.timestep_safety * best;
}

// --- forces -------------------------------------------------------------------

template <class Dim>
void Simulation<Dim>::integrate() {
  const double dt = dt_;
  const double alpha = params_.local_damping;
  const Vec3 g = params_.gravity;
  const double vmax2 = params_.max_speed * params_.max_speed;
  const Vec3 span = params_.domain_hi - params_.domain_lo;
  const Vec3 dom_lo = params_.domain_lo - span, dom_hi = params_.domain_hi + span;
  // The damping's count is a template flag: a test inside the loop slows the kernel too.
  auto body = [&](std::size_t i, auto count_damping) {
    Vec3 f = p_.external[i] + p_.mass[i] * g;
    Vec3 m = Vec3::Zero();
    for (std::uint32_t e = gather_start_[i]; e < gather_start_[i + 1]; ++e) {
      // Branch-free: which side a ball is on follows no pattern a predictor learns.
      // sign * force is exactly +-force, so the sums are those of f += / f -=.
      const std::uint32_t code = gather_entry_[e];
      const std::uint32_t side = code & 1u;
      const PairOutput& o = out_[code >> 1];
      const double sign = static_cast<double>(2 * static_cast<int>(side) - 1);
      f += sign * o.force_j;
      m += o.moment[side];
    }
    for (std::uint32_t e = wall_contact_start_[i]; e < wall_contact_start_[i + 1]; ++e) {
      f += wall_contacts_[e].force;
      m += wall_contacts_[e].moment;
    }
    Dim::project_translation(f);
    Dim::project_rotation(m);
    p_.force[i] = f;
    p_.moment[i] = m;
    if (p_.frozen[i]) return;
    // The damping force d = damped(F) - F, times the velocity at t (the mean of the two
    // half steps') dt: the share of the step's change of kinetic energy that d makes, so
    // that kinetic energy, the work of the forces and the damping's balance step by step.
    const Vec3 v0 = p_.v[i], w0 = p_.w[i];
    const Vec3 fd = damped(f, v0, alpha), md = damped(m, w0, alpha);
    p_.v[i] += fd * (p_.inv_mass[i] * dt);
    p_.w[i] += md * (p_.inv_inertia[i] * dt);
    if constexpr (decltype(count_damping)::value)
      p_.damping_work[i] -= 0.5 * ((fd - f).dot(v0 + p_.v[i]) + (md - m).dot(w0 + p_.w[i])) * dt;
    p_.x[i] += p_.v[i] * dt;
    const Vec3& x = p_.x[i];
    const double v2 = p_.v[i].squaredNorm();
    // (frozen balls returned above)
    if (!(v2 <= vmax2) || !std::isfinite(x.sum()) || (x.array() < dom_lo.array()).any() ||
        (x.array() > dom_hi.array()).any())
      step_flags_.fetch_or(kFlagBlowup, std::memory_order_relaxed);
    if ((x - x_at_build_[i]).squaredNorm() > move_allowance2_[i])
      step_flags_.fetch_or(kFlagRebuild, std::memory_order_relaxed);
  };
  if (params_.count_damping_energy)
    parallel_range(p_.size(), 512, [&](std::size_t i) { body(i, std::true_type{}); });
  else
    parallel_range(p_.size(), 512, [&](std::size_t i) { body(i, std::false_type{}); });
}

template <class Dim>
void Simulation<Dim>::freeze_ball(std::size_t i) {
  if (p_.frozen.at(i)) return;
  p_.frozen[i] = 1;
  p_.v[i].setZero();
  p_.w[i].setZero();
  ++escaped_;
  rebuild_needed_ = true;
}

template <class Dim>
void Simulation<Dim>::finish_step() {
  unsigned flags = step_flags_.exchange(0);
  if ((flags & kFlagBlowup) && params_.freeze_escaped) {
    // Debris beyond the scene stops there; anything else is a real blow-up.
    const Vec3 span = params_.domain_hi - params_.domain_lo;
    bool other = false;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      if (p_.frozen[i]) continue;
      const Vec3& x = p_.x[i];
      const bool finite = std::isfinite(x.sum()) && std::isfinite(p_.v[i].sum());
      const bool outside = (x.array() < (params_.domain_lo - span).array()).any() ||
                           (x.array() > (params_.domain_hi + span).array()).any();
      if (finite && outside && p_.v[i].norm() <= params_.max_speed) {
        p_.frozen[i] = 1;
        p_.v[i].setZero();
        p_.w[i].setZero();
        ++escaped_;
        rebuild_needed_ = true;  // out of every contact list
      } else if (!finite || p_.v[i].norm() > params_.max_speed) {
        other = true;
      }
    }
    if (!other) flags &= ~kFlagBlowup;
  }
  if (flags & kFlagBlowup) {
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const Vec3& x = p_.x[i];
      if (!std::isfinite(x.sum()) || !std::isfinite(p_.v[i].sum()))
        throw SimulationError(fmt::format(
            "blow-up at step {} (t = {:.6g} s): ball {} has a non-finite position or velocity",
            steps_, time_, i));
      if (p_.v[i].norm() > params_.max_speed)
        throw SimulationError(
            fmt::format("blow-up at step {} (t = {:.6g} s): ball {} (radius {:.3g} mm, at ({:.4g}, "
                        "{:.4g}, {:.4g}) mm) "
                        "moves at {:.3g} m/s (limit {:.3g} m/s)",
                        steps_, time_, i, p_.radius[i] * 1e3, x.x() * 1e3, x.y() * 1e3, x.z() * 1e3,
                        p_.v[i].norm(), params_.max_speed));
    }
    const Vec3 span = params_.domain_hi - params_.domain_lo;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const Vec3& x = p_.x[i];
      if ((x.array() < (params_.domain_lo - span).array()).any() ||
          (x.array() > (params_.domain_hi + span).array()).any())
        throw SimulationError(fmt::format(
            "lost balls at step {} (t = {:.6g} s): ball {} at ({:.4g}, {:.4g}, {:.4g}) mm, moving "
            "at {:.3g} m/s, left the domain far behind the walls",
            steps_, time_, p_.id[i], x.x() * 1e3, x.y() * 1e3, x.z() * 1e3, p_.v[i].norm()));
    }
    throw SimulationError(fmt::format("lost balls at step {} (t = {:.6g} s)", steps_, time_));
  }
  if (flags & kFlagBondBroke) {
    // In bond order, whichever thread saw a bond break first. A bond breaks once: its
    // lane is not intact after.
    std::sort(broken_now_.begin(), broken_now_.end());
    for (const std::uint32_t k : broken_now_) {
      const BondedPair& b = bonds_[k];
      const Vec3 d = p_.x[b.j] - p_.x[b.i];
      const double dist = d.norm();
      const double overlap = p_.radius[b.i] + p_.radius[b.j] - dist;
      Crack c;
      c.time = time_;
      c.position = p_.x[b.i] + (p_.radius[b.i] - 0.5 * overlap) * d / dist;
      c.mode = b.mode;
      c.radius = b.radius;
      c.phase = phase_;
      c.i = p_.id[b.i];
      c.j = p_.id[b.j];
      cracks_.push_back(c);
    }
    broken_now_.clear();
  }
  if (flags & kFlagRebuild) rebuild_needed_ = true;
  const auto& walls = walls_.walls();
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (walls[w].velocity.squaredNorm() > 0.0)
      walls_.translate(static_cast<int>(w), walls[w].velocity * dt_);
    if (w < wall_disp_at_build_.size() &&
        (walls[w].displacement - wall_disp_at_build_[w]).squaredNorm() > 0.25 * skin_ * skin_)
      rebuild_needed_ = true;
  }
  for (WallFace& f : walls_.faces()) f.force.setZero();
  for (const WallContact& wc : wall_contacts_) walls_.faces()[wc.face].force -= wc.force;
  time_ += dt_;
  ++steps_;
}

template void Simulation<Space3D>::update_timestep();
template void Simulation<Space3D>::integrate();
template void Simulation<Space3D>::freeze_ball(std::size_t i);
template void Simulation<Space3D>::finish_step();
template void Simulation<Plane2D>::update_timestep();
template void Simulation<Plane2D>::integrate();
template void Simulation<Plane2D>::freeze_ball(std::size_t i);
template void Simulation<Plane2D>::finish_step();

}  // namespace rockcut
