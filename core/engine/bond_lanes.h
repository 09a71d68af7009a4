// The bonded-pair kernel's lanes: a batch of bonded pairs (bond + linear contact) in
// structure-of-arrays form, and the loop that runs the pair laws over them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "core/engine/contact_linear.h"
#include "core/engine/parallel_bond.h"

namespace rockcut {

// Bonded pairs are evaluated kBondBatch at a time: gathered into lanes, the laws run
// once per lane in a loop the compiler vectorises (4 or 8 pairs an instruction), then
// scattered back. Batches are cut by bond index, never by thread, so the results do
// not depend on the thread count.
constexpr std::size_t kBondBatch = 16;
using Lanes3 = double[3][kBondBatch];

[[gnu::always_inline]] inline Triple lane(const Lanes3& a, std::size_t l) {
  return {a[0][l], a[1][l], a[2][l]};
}
template <class V>
[[gnu::always_inline]] inline void set_lane(Lanes3& a, std::size_t l, const V& v) {
  if constexpr (std::is_same_v<V, Triple>) {
    a[0][l] = v.x;
    a[1][l] = v.y;
    a[2][l] = v.z;
  } else {
    a[0][l] = v.x();
    a[1][l] = v.y();
    a[2][l] = v.z();
  }
}
inline Vec3 to_vec3(const Lanes3& a, std::size_t l) { return Vec3(a[0][l], a[1][l], a[2][l]); }

// The laws of a bonded pair follow from its two radii, the bond's radius and the card's
// moduli. The lanes compute them each step instead of storing them: the step streams
// the batches from memory, and the nine stored laws were a third of a lane's bytes.
// Same expressions as the laws' own constructors, so the same bits.
struct BondedPairLaws {
  double bond_modulus, bond_kn_ks, contact_modulus, contact_kn_ks, friction;

  template <class Dim>
  [[gnu::always_inline]] ParallelBond bond(double rb, double ri, double rj) const {
    return ParallelBond::make<Dim>(bond_modulus, bond_kn_ks, rb, ri, rj);
  }
  template <class Dim>
  [[gnu::always_inline]] LinearContact contact(double ri, double rj) const {
    const double kn = Dim::contact_stiffness(contact_modulus, ri, rj);
    return LinearContact{kn, kn / contact_kn_ks, friction};
  }
};

// The bonded pairs of one batch as the engine keeps them while it runs: which balls,
// the bond's state and the contact's shear history, the bond's radius, the strengths.
// Lanes past the last bond repeat a real pair with `intact` 0 and are never read back.
struct BondBlock {
  std::uint32_t i[kBondBatch], j[kBondBatch];
  double normal_force[kBondBatch], twist[kBondBatch];
  Lanes3 shear_force, bending, contact_shear;
  double bond_radius[kBondBatch];
  double tensile_strength[kBondBatch], shear_strength[kBondBatch];
  std::int64_t intact[kBondBatch];
};

// The balls' motion at each lane's two ends, and what the step gives back.
struct PairLanes {
  Lanes3 xi, xj, vi, vj, wi, wj;
  double ri[kBondBatch], rj[kBondBatch];
  Lanes3 force, moment_i, moment_j;  // on j; moments on i and j
  std::int64_t failed[kBondBatch];   // BondMode of a bond that broke in this step, else Intact
};

// One step of every lane: the state in `b` advances, the forces go to `p`. Same laws,
// same order of operations as evaluating each pair with Vec3 (test:
// BondLanes.MatchTheScalarLawsPairByPair3D/2D); only the compiler's fused multiply-adds
// may differ, at rounding level.
template <class Dim>
inline void evaluate_bond_lanes(BondBlock& __restrict b, PairLanes& __restrict p, double dt,
                                const BondedPairLaws& laws) {
  for (std::size_t l = 0; l < kBondBatch; ++l) {
    const PairKinematicsOf<Triple> kin =
        pair_kinematics_of<Triple>(lane(p.xi, l), lane(p.xj, l), p.ri[l], p.rj[l], lane(p.vi, l),
                                   lane(p.vj, l), lane(p.wi, l), lane(p.wj, l), dt);
    Triple contact_shear = lane(b.contact_shear, l);
    double fn;
    const LinearContact contact = laws.contact<Dim>(p.ri[l], p.rj[l]);
    const Triple fc = contact.evaluate(kin, dt, contact_shear, fn);
    const ParallelBond law = laws.bond<Dim>(b.bond_radius[l], p.ri[l], p.rj[l]);
    BondStateOf<Triple> st{b.normal_force[l], lane(b.shear_force, l), b.twist[l],
                           lane(b.bending, l)};
    Triple mb;
    const Triple fb = law.evaluate(kin, dt, st, mb);
    // BondMode's values, as 64-bit lanes (a byte-wide enum here would stop the loop
    // vectorising): tension is tested first, as ParallelBond::failure does.
    const bool tension = law.breaks_in_tension(st, b.tensile_strength[l]);
    const bool shear = law.breaks_in_shear(st, b.shear_strength[l]);
    const std::int64_t failed = tension ? static_cast<std::int64_t>(BondMode::Tension)
                                : shear ? static_cast<std::int64_t>(BondMode::Shear)
                                        : 0;
    // A bond that breaks now carries nothing from this step on; its state resets.
    const bool carries = b.intact[l] != 0 && failed == 0;
    const Triple none{0.0, 0.0, 0.0};
    const Triple f = select(carries, fc + fb, fc);
    const Triple m = select(carries, mb, none);
    set_lane(b.contact_shear, l, contact_shear);
    b.normal_force[l] = carries ? st.normal_force : 0.0;
    b.twist[l] = carries ? st.twist : 0.0;
    set_lane(b.shear_force, l, select(carries, st.shear_force, none));
    set_lane(b.bending, l, select(carries, st.bending, none));
    p.failed[l] = b.intact[l] != 0 ? failed : 0;
    b.intact[l] = carries ? 1 : 0;
    const Triple nxf = cross(kin.normal, f);
    set_lane(p.force, l, f);
    set_lane(p.moment_i, l, (-kin.arm_i) * nxf - m);
    set_lane(p.moment_j, l, (-kin.arm_j) * nxf + m);
  }
}

}  // namespace rockcut
