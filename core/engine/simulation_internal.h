// The pieces that the parts of Simulation share (simulation.cpp, simulation_neighbours.cpp,
// simulation_forces.cpp, simulation_walls.cpp, simulation_motion.cpp): the step's flags,
// the parallel loop, prefetching, local damping and the walls' bounding boxes. Included by
// those files only.
#pragma once

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "core/engine/vec.h"
#include "core/engine/walls.h"

namespace rockcut {

inline constexpr unsigned kFlagRebuild = 1u;
inline constexpr unsigned kFlagBondBroke = 2u;
inline constexpr unsigned kFlagBlowup = 4u;

template <class F>
inline void parallel_range(std::size_t n, std::size_t grain, F&& f) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t k = r.begin(); k != r.end(); ++k) f(k);
                    });
}

inline double sign(double v) { return (v > 0.0) - (v < 0.0); }

// Asks for both cache lines of a record of 65-80 bytes: at the 16-byte alignment of
// vector storage it spans two, those of its first and last bytes.
template <class T>
inline void prefetch_record(const T* record) {
  static_assert(sizeof(T) > 64 && sizeof(T) <= 80);
  const char* at = reinterpret_cast<const char*>(record);
  __builtin_prefetch(at);
  __builtin_prefetch(at + sizeof(T) - 1);
}

// Local (non-viscous) damping, PFC style: each component loses alpha |F| against
// the direction of motion.
[[gnu::always_inline]] inline Vec3 damped(const Vec3& f, const Vec3& v, double alpha) {
  return Vec3(f.x() - alpha * std::abs(f.x()) * sign(v.x()),
              f.y() - alpha * std::abs(f.y()) * sign(v.y()),
              f.z() - alpha * std::abs(f.z()) * sign(v.z()));
}

// Bounding boxes of the active walls and of each of their faces (planes are unbounded).
struct FaceBox {
  Vec3 lo, hi;
  bool bounded;
  bool excludes(const Vec3& x, double reach) const {
    return bounded &&
           ((x.array() < lo.array() - reach).any() || (x.array() > hi.array() + reach).any());
  }
};
struct WallBoxes {
  FaceBox box;
  std::vector<std::pair<int, FaceBox>> faces;
};

inline std::vector<WallBoxes> active_wall_boxes(const WallSet& walls) {
  std::vector<WallBoxes> active;
  for (const Wall& w : walls.walls()) {
    if (!w.active || w.faces.empty()) continue;
    WallBoxes wf;
    wf.box = {Vec3::Constant(std::numeric_limits<double>::max()),
              Vec3::Constant(-std::numeric_limits<double>::max()), true};
    for (int fi : w.faces) {
      const WallFace& f = walls.faces()[static_cast<std::size_t>(fi)];
      FaceBox b{f.a, f.a, f.kind != FaceKind::Plane};
      if (f.kind != FaceKind::Plane) {
        b.lo = b.lo.cwiseMin(f.b);
        b.hi = b.hi.cwiseMax(f.b);
      }
      if (f.kind == FaceKind::Triangle) {
        b.lo = b.lo.cwiseMin(f.c);
        b.hi = b.hi.cwiseMax(f.c);
      }
      wf.box.bounded = wf.box.bounded && b.bounded;
      wf.box.lo = wf.box.lo.cwiseMin(b.lo);
      wf.box.hi = wf.box.hi.cwiseMax(b.hi);
      wf.faces.emplace_back(fi, b);
    }
    active.push_back(std::move(wf));
  }
  return active;
}

// Whether a face is a ball's wall candidate: within its radius + skin (a plane also
// from behind, down to that depth).
inline bool wall_candidate(const WallFace& f, const FaceDistance& d, double reach) {
  return d.distance < reach && !(f.kind == FaceKind::Plane && d.distance < -reach);
}

}  // namespace rockcut
