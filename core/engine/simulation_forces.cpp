// Simulation, the force-displacement law of ball pairs: the bonded pairs in SIMD lanes
// (blocks, gather, scatter) and the unbonded contacts.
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

#include "core/engine/bond_lanes.h"
#include "core/engine/lane_transpose.h"
#include "core/engine/simulation.h"
#include "core/engine/simulation_internal.h"

namespace rockcut {

template <class Dim>
void Simulation<Dim>::build_bond_blocks() {
  const std::size_t nl = lane_bond_.size();
  bond_blocks_.assign((nl + kBondBatch - 1) / kBondBatch, BondBlock{});
  // Laid out anew each time a broken pair comes back (select_bond_lanes): in parallel.
  arena_->execute([&] {
    parallel_range(bond_blocks_.size(), 64, [&](std::size_t blk) {
      BondBlock& out = bond_blocks_[blk];
      for (std::size_t l = 0; l < kBondBatch; ++l) {
        const std::size_t s = blk * kBondBatch + l;
        const BondedPair& b = bonds_[lane_bond_[std::min(s, nl - 1)]];
        const bool real = s < nl;
        out.i[l] = b.i;
        out.j[l] = b.j;
        const BondState st = real ? b.state : BondState{};
        out.normal_force[l] = st.normal_force;
        out.twist[l] = st.twist;
        set_lane(out.shear_force, l, st.shear_force);
        set_lane(out.bending, l, st.bending);
        set_lane(out.contact_shear, l, real ? b.contact_shear : Vec3::Zero());
        out.bond_radius[l] = b.radius;
        out.tensile_strength[l] = b.tensile_strength;
        out.shear_strength[l] = b.shear_strength;
        out.intact[l] = real && b.mode == BondMode::Intact ? 1 : 0;
      }
    });
  });
  bond_blocks_stale_ = false;
  bond_state_in_blocks_ = false;
}

template <class Dim>
void Simulation<Dim>::sync_bond_state() const {
  if (!bond_state_in_blocks_) return;
  arena_->execute([&] {
    parallel_range(lane_bond_.size(), 1024, [&](std::size_t s) {
      const BondBlock& blk = bond_blocks_[s / kBondBatch];
      const std::size_t l = s % kBondBatch;
      BondedPair& b = bonds_[lane_bond_[s]];
      b.state.normal_force = blk.normal_force[l];
      b.state.twist = blk.twist[l];
      b.state.shear_force = to_vec3(blk.shear_force, l);
      b.state.bending = to_vec3(blk.bending, l);
      b.contact_shear = to_vec3(blk.contact_shear, l);
    });
  });
  bond_state_in_blocks_ = false;
}

// A quarter of a thesis cut's bonds break, and most of their balls part: such a pair
// gives exactly nothing (no bond, no contact, a shear history reset out of contact), yet
// costs the lanes as much as an intact one. A broken bond stays in the lanes while its
// balls may touch before the next rebuild, each ball moving at most its allowance; the
// rest are dropped, and taken back once they may touch again. Dropping only zeros
// changes no sum. The lanes are laid out anew when a pair must come back, or when the
// dropped ones are worth it.
template <class Dim>
void Simulation<Dim>::select_bond_lanes() {
  std::vector<std::uint32_t> want;
  want.reserve(lane_bond_.size());
  bool comes_back = false;
  std::size_t droppable = 0;
  std::size_t lane = 0;  // lane_bond_ is in bond order: walked beside k
  for (std::size_t k = 0; k < bonds_.size(); ++k) {
    const BondedPair& b = bonds_[k];
    const bool in_lanes = lane < lane_bond_.size() && lane_bond_[lane] == k;
    if (in_lanes) ++lane;
    bool keep = b.mode == BondMode::Intact;
    if (!keep) {
      // Dropped a skin beyond what is needed, so that a pair at the edge does not come
      // and go at every rebuild.
      const double reach = (p_.radius[b.i] + p_.radius[b.j] + std::sqrt(move_allowance2_[b.i]) +
                            std::sqrt(move_allowance2_[b.j])) *
                           (1.0 + 1e-6);
      const double d2 = (p_.x[b.j] - p_.x[b.i]).squaredNorm();
      const bool must = d2 <= reach * reach;
      keep = must || (in_lanes && d2 <= (reach + skin_) * (reach + skin_));
      if (must && !in_lanes) comes_back = true;
    }
    if (keep) want.push_back(static_cast<std::uint32_t>(k));
    if (!keep && in_lanes) ++droppable;
  }
  if (!comes_back && (droppable == 0 || droppable * 16 < lane_bond_.size())) return;
  sync_bond_state();
  lane_bond_ = std::move(want);
  build_bond_blocks();
}

template <class Dim>
void Simulation<Dim>::build_gather() {
  const std::size_t n = p_.size();
  const std::size_t nl = lane_bond_.size();
  out_.assign(nl + contacts_.size(), PairOutput{Vec3::Zero(), {Vec3::Zero(), Vec3::Zero()}});
  gather_start_.assign(n + 1, 0);
  for (const std::uint32_t k : lane_bond_) {
    ++gather_start_[bonds_[k].i + 1];
    ++gather_start_[bonds_[k].j + 1];
  }
  for (const ContactPair& c : contacts_) {
    ++gather_start_[c.i + 1];
    ++gather_start_[c.j + 1];
  }
  std::partial_sum(gather_start_.begin(), gather_start_.end(), gather_start_.begin());
  gather_entry_.assign(gather_start_[n], 0);
  std::vector<std::uint32_t> fill(gather_start_.begin(), gather_start_.end() - 1);
  for (std::size_t s = 0; s < nl; ++s) {
    const BondedPair& b = bonds_[lane_bond_[s]];
    gather_entry_[fill[b.i]++] = static_cast<std::uint32_t>(s << 1);
    gather_entry_[fill[b.j]++] = static_cast<std::uint32_t>((s << 1) | 1u);
  }
  for (std::size_t k = 0; k < contacts_.size(); ++k) {
    const std::size_t idx = nl + k;
    gather_entry_[fill[contacts_[k].i]++] = static_cast<std::uint32_t>(idx << 1);
    gather_entry_[fill[contacts_[k].j]++] = static_cast<std::uint32_t>((idx << 1) | 1u);
  }
}

// dt = safety * min sqrt(m / sum k) over balls, translational and rotational. Every
// pair within the cut-off counts, touching or not, so that contacts forming before
// the next rebuild cannot make the step unstable.

template <class Dim>
void Simulation<Dim>::pack_motion() {
  motion_.resize(p_.size());
  parallel_range(p_.size(), 2048, [&](std::size_t i) {
    const Vec3 &x = p_.x[i], &v = p_.v[i], &w = p_.w[i];
    motion_[i] = BallMotion{
        {x.x(), x.y(), x.z()}, {v.x(), v.y(), v.z()}, {w.x(), w.y(), w.z()}, p_.radius[i]};
  });
}

static_assert(kBondBatch % 8 == 0, "the lanes move in groups of eight");

template <class Dim>
void Simulation<Dim>::gather_motion(const BondBlock& blk, PairLanes& lanes) const {
  for (std::size_t l0 = 0; l0 < kBondBatch; l0 += 8) {
    const double* at_i[8];
    const double* at_j[8];
    for (std::size_t k = 0; k < 8; ++k) {
      at_i[k] = reinterpret_cast<const double*>(&motion_[blk.i[l0 + k]]);
      at_j[k] = reinterpret_cast<const double*>(&motion_[blk.j[l0 + k]]);
    }
    transpose8x8(at_i, {&lanes.xi[0][l0], &lanes.xi[1][l0], &lanes.xi[2][l0], &lanes.vi[0][l0],
                        &lanes.vi[1][l0], &lanes.vi[2][l0], &lanes.wi[0][l0], &lanes.wi[1][l0]});
    transpose8x8(at_j, {&lanes.xj[0][l0], &lanes.xj[1][l0], &lanes.xj[2][l0], &lanes.vj[0][l0],
                        &lanes.vj[1][l0], &lanes.vj[2][l0], &lanes.wj[0][l0], &lanes.wj[1][l0]});
    for (std::size_t k = 0; k < 8; ++k) {
      const BallMotion& a = motion_[blk.i[l0 + k]];
      const BallMotion& b = motion_[blk.j[l0 + k]];
      lanes.wi[2][l0 + k] = a.w[2];
      lanes.wj[2][l0 + k] = b.w[2];
      lanes.ri[l0 + k] = a.radius;
      lanes.rj[l0 + k] = b.radius;
    }
  }
}

template <class Dim>
void Simulation<Dim>::put_bond_outputs(const PairLanes& lanes, std::size_t k0, std::size_t real) {
  std::size_t l0 = 0;
  for (; l0 + 8 <= real; l0 += 8) {
    double* rows[8];
    for (std::size_t k = 0; k < 8; ++k) rows[k] = reinterpret_cast<double*>(&out_[k0 + l0 + k]);
    transpose8x8({&lanes.force[0][l0], &lanes.force[1][l0], &lanes.force[2][l0],
                  &lanes.moment_i[0][l0], &lanes.moment_i[1][l0], &lanes.moment_i[2][l0],
                  &lanes.moment_j[0][l0], &lanes.moment_j[1][l0]},
                 rows);
    for (std::size_t k = 0; k < 8; ++k) out_[k0 + l0 + k].moment[1].z() = lanes.moment_j[2][l0 + k];
  }
  for (std::size_t l = l0; l < real; ++l)  // the last bonds, fewer than eight
    out_[k0 + l] = PairOutput{to_vec3(lanes.force, l),
                              {to_vec3(lanes.moment_i, l), to_vec3(lanes.moment_j, l)}};
}

template <class Dim>
void Simulation<Dim>::compute_bond_forces() {
  const double dt = dt_;
  const BondedPairLaws laws = pair_laws();
  const std::size_t nl = lane_bond_.size();
  parallel_range(bond_blocks_.size(), 32, [&](std::size_t batch) {
    BondBlock& blk = bond_blocks_[batch];
    // The blocks stream from memory in batch order, but a 2 kB record read in sixteen
    // places is not a stream the hardware prefetcher follows.
    if (batch + 2 < bond_blocks_.size()) {
      const char* ahead = reinterpret_cast<const char*>(&bond_blocks_[batch + 2]);
      for (std::size_t at = 0; at < sizeof(BondBlock); at += 64) __builtin_prefetch(ahead + at, 1);
    }
    PairLanes lanes;
    gather_motion(blk, lanes);
    // The next batch's balls, while this one's laws run (its indices came in with the
    // prefetch above).
    if (batch + 1 < bond_blocks_.size()) {
      const BondBlock& next = bond_blocks_[batch + 1];
      for (std::size_t l = 0; l < kBondBatch; ++l) {
        prefetch_record(&motion_[next.i[l]]);
        prefetch_record(&motion_[next.j[l]]);
      }
    }
    evaluate_bond_lanes<Dim>(blk, lanes, dt, laws);
    const std::size_t k0 = batch * kBondBatch;
    const std::size_t real = std::min(kBondBatch, nl - k0);
    for (std::size_t l = 0; l < real; ++l) {
      if (lanes.failed[l] != 0) {
        const std::uint32_t k = lane_bond_[k0 + l];
        bonds_[k].mode = static_cast<BondMode>(lanes.failed[l]);
        step_flags_.fetch_or(kFlagBondBroke, std::memory_order_relaxed);
        const std::lock_guard<std::mutex> lock(broken_mutex_);  // a few bonds a step at most
        broken_now_.push_back(k);
      }
    }
    put_bond_outputs(lanes, k0, real);
  });
  bond_state_in_blocks_ = true;
}

template <class Dim>
void Simulation<Dim>::compute_contact_forces() {
  const double dt = dt_;
  const std::size_t nl = lane_bond_.size();
  const BondedPairLaws laws = pair_laws();
  parallel_range(contacts_.size(), 1024, [&](std::size_t k) {
    ContactPair& c = contacts_[k];
    // A ball's motion in one record: two cache lines, where x, v, w and r are four.
    const BallMotion &a = motion_[c.i], &b = motion_[c.j];
    const Vec3 xi(a.x), xj(b.x);
    const Vec3 d = xj - xi;
    const double reach = a.radius + b.radius;
    if (d.squaredNorm() >= reach * reach) {
      c.shear.setZero();
      out_[nl + k] = PairOutput{Vec3::Zero(), {Vec3::Zero(), Vec3::Zero()}};
      return;
    }
    const PairKinematics kin =
        pair_kinematics(xi, xj, a.radius, b.radius, Vec3(a.v), Vec3(b.v), Vec3(a.w), Vec3(b.w), dt);
    double fn;
    const Vec3 f = laws.contact<Dim>(a.radius, b.radius).evaluate(kin, dt, c.shear, fn);
    const Vec3 nxf = kin.normal.cross(f);
    out_[nl + k] = PairOutput{f, {-kin.arm_i * nxf, -kin.arm_j * nxf}};
  });
}

// A wall is a convex body, so a ball touches it at one point: that of its nearest face
// (ties to the first). Faces side by side all reach a ball near their shared edge or
// vertex, and each counting its own overlap multiplied the force there (a grain at
// the centre of a cutter's 96-triangle face got 96 contacts). The shear spring stays
// with the ball and wall when the nearest face changes: sliding across a facet edge is
// not a new contact.

template void Simulation<Space3D>::build_bond_blocks();
template void Simulation<Space3D>::sync_bond_state() const;
template void Simulation<Space3D>::select_bond_lanes();
template void Simulation<Space3D>::build_gather();
template void Simulation<Space3D>::pack_motion();
template void Simulation<Space3D>::gather_motion(const BondBlock& blk, PairLanes& lanes) const;
template void Simulation<Space3D>::put_bond_outputs(const PairLanes& lanes, std::size_t k0,
                                                    std::size_t real);
template void Simulation<Space3D>::compute_bond_forces();
template void Simulation<Space3D>::compute_contact_forces();
template void Simulation<Plane2D>::build_bond_blocks();
template void Simulation<Plane2D>::sync_bond_state() const;
template void Simulation<Plane2D>::select_bond_lanes();
template void Simulation<Plane2D>::build_gather();
template void Simulation<Plane2D>::pack_motion();
template void Simulation<Plane2D>::gather_motion(const BondBlock& blk, PairLanes& lanes) const;
template void Simulation<Plane2D>::put_bond_outputs(const PairLanes& lanes, std::size_t k0,
                                                    std::size_t real);
template void Simulation<Plane2D>::compute_bond_forces();
template void Simulation<Plane2D>::compute_contact_forces();

}  // namespace rockcut
