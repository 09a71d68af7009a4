// Simulation, the walls: the ball-wall candidates of a rebuild and the wall forces.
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
void Simulation<Dim>::find_wall_contacts(const std::vector<WallBoxes>& active) {
  const std::size_t n = p_.size();
  const auto& faces = walls_.faces();
  auto for_candidates = [&](std::uint32_t i, auto&& emit) {
    if (p_.frozen[i]) return;
    const Vec3& x = p_.x[i];
    const double reach = p_.radius[i] + skin_ + reach_extra_[i];
    for (const WallBoxes& w : active) {
      if (w.box.excludes(x, reach)) continue;
      for (const auto& [fi, box] : w.faces) {
        if (box.excludes(x, reach)) continue;
        const WallFace& f = faces[static_cast<std::size_t>(fi)];
        if (wall_candidate(f, face_distance(f, x), reach)) emit(fi);
      }
    }
  };

  std::vector<WallContact> old = std::move(wall_contacts_);
  std::vector<std::uint32_t> old_start(n + 1, 0);
  for (const WallContact& wc : old)
    if (wc.particle < n) ++old_start[wc.particle + 1];
  std::partial_sum(old_start.begin(), old_start.end(), old_start.begin());
  std::vector<std::uint32_t> count(n + 1, 0);
  arena_->execute([&] {
    parallel_range(n, 256, [&](std::size_t i) {
      std::uint32_t c = 0;
      for_candidates(static_cast<std::uint32_t>(i), [&](int) { ++c; });
      count[i + 1] = c;
    });
  });
  std::partial_sum(count.begin(), count.end(), count.begin());
  wall_contacts_.assign(count[n], WallContact{});
  arena_->execute([&] {
    parallel_range(n, 256, [&](std::size_t i) {
      std::uint32_t k = count[i];
      for_candidates(static_cast<std::uint32_t>(i), [&](int fi) {
        WallContact& wc = wall_contacts_[k++];
        wc.particle = static_cast<std::uint32_t>(i);
        wc.face = fi;
        for (std::uint32_t o = old_start[i]; o < old_start[i + 1]; ++o)
          if (old[o].face == fi) {
            wc.shear = old[o].shear;
            wc.touching = old[o].touching;
          }
      });
    });
  });
  wall_contact_start_ = std::move(count);
  wall_balls_.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (wall_contact_start_[i + 1] > wall_contact_start_[i])
      wall_balls_.push_back(static_cast<std::uint32_t>(i));
}

// Between rebuilds a ball may move half the skin: any pair left off the lists is at
// least a skin apart. A fast ball with room around it (a grain thrown off the crushed
// zone) may move half its real clearance c instead: two balls moving c_i / 2 and c_j / 2
// close a gap of at least max(c_i, c_j) by less than that, and so do a ball and a wall
// that moves at most half a skin. Grains in free flight asked for a full rebuild every
// ~15 steps of a thesis cut before.

template <class Dim>
void Simulation<Dim>::compute_wall_forces() {
  const double dt = dt_;
  const auto& faces = walls_.faces();
  const auto& walls = walls_.walls();
  // Most balls are far from every wall: only those with a candidate face are visited.
  parallel_range(wall_balls_.size(), 64, [&](std::size_t e) {
    const std::uint32_t i = wall_balls_[e];
    const std::uint32_t end = wall_contact_start_[i + 1];
    for (std::uint32_t g0 = wall_contact_start_[i], g1; g0 < end; g0 = g1) {
      const int wall_index = wall_of(wall_contacts_[g0]);
      g1 = g0 + 1;
      while (g1 < end && wall_of(wall_contacts_[g1]) == wall_index) ++g1;
      const Wall& wall = walls[static_cast<std::size_t>(wall_index)];
      std::uint32_t nearest = end;
      FaceDistance d;
      Vec3 shear = Vec3::Zero();
      for (std::uint32_t e = g0; e < g1; ++e) {
        WallContact& wc = wall_contacts_[e];
        if (wc.touching) shear = wc.shear;
        wc.touching = false;
        wc.shear.setZero();
        wc.force.setZero();
        wc.moment.setZero();
        if (!wall.active) continue;
        const WallFace& face = faces[static_cast<std::size_t>(wc.face)];
        // A ball farther from a triangle's plane than its radius cannot touch the
        // triangle: most of a cutter mesh's candidates end here, before the closest point.
        if (face.kind == FaceKind::Triangle &&
            std::abs((p_.x[i] - face.a).dot(face.normal)) > p_.radius[i])
          continue;
        const FaceDistance fd = face_distance(face, p_.x[i]);
        if (fd.distance < p_.radius[i] && (nearest == end || fd.distance < d.distance)) {
          nearest = e;
          d = fd;
        }
      }
      if (nearest == end) continue;
      WallContact& wc = wall_contacts_[nearest];
      const double overlap = p_.radius[i] - d.distance;
      const double kn = LinearContact::series(p_.kn_ball[i], wall.normal_stiffness);
      const double ks = LinearContact::series(p_.kn_ball[i] / params_.contact_kn_ks,
                                              wall.normal_stiffness / wall.kn_ks);
      const double mu = std::min(params_.friction, wall.friction);
      const Vec3& n = d.normal;  // from the face to the ball
      const Vec3 arm = -(p_.radius[i] - 0.5 * overlap) * n;
      const Vec3 v = p_.v[i] + p_.w[i].cross(arm) - wall.velocity;
      const Vec3 vs = v - v.dot(n) * n;
      rotate_into_plane(shear, n, p_.w[i] * dt);
      shear -= ks * dt * vs;
      const double fn = kn * overlap;
      const double s2 = shear.squaredNorm();
      if (s2 > mu * mu * fn * fn) shear *= mu * fn / std::sqrt(s2);
      wc.touching = true;
      wc.shear = shear;
      wc.force = fn * n + shear;
      wc.moment = arm.cross(wc.force);
    }
  });
}

template void Simulation<Space3D>::find_wall_contacts(const std::vector<WallBoxes>& active);
template void Simulation<Space3D>::compute_wall_forces();
template void Simulation<Plane2D>::find_wall_contacts(const std::vector<WallBoxes>& active);
template void Simulation<Plane2D>::compute_wall_forces();

}  // namespace rockcut
