// Snapshots that ParaView opens: VTK XML PolyData (.vtp, "ascii" format) for the balls,
// the cracks and the cutter mesh, and .pvd collections that make a series of them an
// animation. Every file is written to a temporary name beside the target and renamed
// into place, so a reader never sees a partial one.
//
// Non-finite numbers cannot be read back by VTK's ASCII parser: NaN is written as 0
// and +-inf as +-DBL_MAX.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/engine/parallel_bond.h"
#include "core/engine/vec.h"

namespace rockcut {

class WallSet;

// The balls. x and radius are required and must have the same length; v, zone, damage
// and id may be empty (written as zeros, or as the storage index for id) or must have
// that length.
struct ParticleSnapshot {
  std::vector<Vec3> x, v;
  std::vector<double> radius;
  std::vector<int> zone;
  std::vector<double> damage;     // broken bonds / installed bonds per ball, 0..1
  std::vector<std::uint32_t> id;  // index in the specimen as loaded
};

// Points with point data "radius", "velocity" (3 components), "speed", "zone", "damage"
// and "id", and one vertex cell per point: ParaView's Glyph filter (sphere, scale by
// "radius", scale factor 2 for a diameter-sized glyph) shows the balls.
void write_particles_vtp(const ParticleSnapshot& s, const std::string& path);

// A broken bond, mode 1 tension, 2 shear.
struct CrackLine {
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();
  int mode = 1;
  double time = 0.0;
};

// One line cell per crack, from a to b (the two ball centres, or a short segment at the
// crack position), with cell data "mode" and "time".
void write_cracks_vtp(const std::vector<CrackLine>& cracks, const std::string& path);

// One named face of the cutter: triangles (3D) and/or segments (2D) and its total force.
struct MeshFace {
  std::string name;
  std::vector<std::array<Vec3, 3>> triangles;
  std::vector<std::array<Vec3, 2>> segments;
  Vec3 force = Vec3::Zero();
};

// Triangles as polygon cells and segments as line cells, with cell data "face_id" (index
// into `faces`) and "force" (the face's total force repeated on each of its cells), and
// field data "face_names" (strings) and "face_force" (one 3-vector per face). VTK orders
// line cells before polygon cells, so all segments come first.
void write_mesh_vtp(const std::vector<MeshFace>& faces, const std::string& path);

// A collection of (timestep, file) entries, one series: ParaView animates the files in
// timestep order (the cutter position in mm, or the time). Files are written as given:
// make them relative to the .pvd's folder so the set can be moved.
void write_pvd(const std::vector<std::pair<double, std::string>>& entries, const std::string& path);

// Faces of `walls` that are triangles or segments (planes have no extent), grouped by
// face name in first-seen order, with the summed force of the faces in each group.
// wall = -1 takes every wall, otherwise only that wall's faces.
std::vector<MeshFace> mesh_faces(const WallSet& walls, int wall = -1);

// Broken bonds / installed bonds for each ball in storage order (the order of
// sim.particles()); 0 for balls without bonds.
template <class Sim>
std::vector<double> damage_per_ball(const Sim& sim) {
  const std::size_t n = sim.particles().size();
  std::vector<std::uint32_t> installed(n, 0), broken(n, 0);
  for (const auto& b : sim.bonds()) {
    ++installed[b.i];
    ++installed[b.j];
    if (b.mode != BondMode::Intact) {
      ++broken[b.i];
      ++broken[b.j];
    }
  }
  std::vector<double> damage(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    if (installed[k] > 0) damage[k] = static_cast<double>(broken[k]) / installed[k];
  }
  return damage;
}

// The balls of a simulation as they are now, with their damage.
template <class Sim>
ParticleSnapshot particle_snapshot(const Sim& sim) {
  const auto& p = sim.particles();
  ParticleSnapshot s;
  s.x = p.x;
  s.v = p.v;
  s.radius = p.radius;
  s.zone.assign(p.zone.begin(), p.zone.end());
  s.damage = damage_per_ball(sim);
  s.id.assign(p.id.begin(), p.id.end());
  return s;
}

// A simulation's cracks as lines between the current centres of the two balls; a crack
// whose ball is gone becomes a segment of its bond's diameter along x at the crack
// position.
template <class Sim>
std::vector<CrackLine> crack_lines(const Sim& sim) {
  const auto& p = sim.particles();
  constexpr std::uint32_t kNone = static_cast<std::uint32_t>(-1);
  std::uint32_t max_id = 0;
  for (std::uint32_t id : p.id) max_id = id > max_id ? id : max_id;
  std::vector<std::uint32_t> slot(p.id.empty() ? 0 : std::size_t{max_id} + 1, kNone);
  for (std::size_t k = 0; k < p.id.size(); ++k) slot[p.id[k]] = static_cast<std::uint32_t>(k);
  const auto find = [&](std::uint32_t id) { return id < slot.size() ? slot[id] : kNone; };
  std::vector<CrackLine> lines;
  lines.reserve(sim.cracks().size());
  for (const auto& c : sim.cracks()) {
    CrackLine l;
    const std::uint32_t i = find(c.i), j = find(c.j);
    if (i != kNone && j != kNone) {
      l.a = p.x[i];
      l.b = p.x[j];
    } else {
      l.a = c.position - c.radius * Vec3::UnitX();
      l.b = c.position + c.radius * Vec3::UnitX();
    }
    l.mode = static_cast<int>(c.mode);
    l.time = c.time;
    lines.push_back(l);
  }
  return lines;
}

}  // namespace rockcut
