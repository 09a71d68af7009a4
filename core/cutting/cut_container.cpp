#include "core/cutting/cut_container.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <stdexcept>

namespace rockcut {

namespace {

const std::vector<std::pair<CutSetup, std::string>> kSetups = {{CutSetup::Block, "block"},
                                                               {CutSetup::Slab, "slab"}};

// Two triangles spanning the rectangle a, a + u, a + u + v, a + v.
void add_rectangle(WallSet& w, int wall, const Vec3& a, const Vec3& u, const Vec3& v) {
  const std::string name = w.walls()[static_cast<std::size_t>(wall)].name;
  w.add_triangle(wall, name, a, a + u, a + u + v);
  w.add_triangle(wall, name, a, a + u + v, a + v);
}

}  // namespace

CutSetup cut_setup(const std::string& name) {
  for (const auto& [s, n] : kSetups)
    if (n == name) return s;
  throw std::invalid_argument(
      fmt::format("unknown setup '{}' (known: {})", name, fmt::join(cut_setup_names(), ", ")));
}

std::string cut_setup_name(CutSetup s) {
  for (const auto& [k, n] : kSetups)
    if (k == s) return n;
  return "block";
}

std::vector<std::string> cut_setup_names() {
  std::vector<std::string> v;
  for (const auto& [s, n] : kSetups) v.push_back(n);
  return v;
}

void add_cut_container(WallSet& w, const ContainerSpec& c) {
  const double kw = c.stiffness;
  const int bottom = w.add_wall("bottom", kw, 1.0, 0.0);
  w.add_plane(bottom, "bottom", Vec3::Zero(), Vec3::UnitZ());
  if (c.dim == 2) {
    const int entry = w.add_wall("entry", kw, 1.0, 0.0);
    w.add_segment(entry, "entry", Vec3(0, 0, c.entry_top), Vec3(0, 0, 0));
    const int far = w.add_wall("far", kw, 1.0, 0.0);
    w.add_segment(far, "far", Vec3(c.length, 0, 0), Vec3(c.length, 0, c.far_top));
    return;
  }
  const bool slab = c.setup == CutSetup::Slab;
  const double half = 0.5 * c.height;
  const double entry_top = slab ? std::min(c.entry_top, half) : c.entry_top;
  // Triangles face both ways; the walls stand on the block's faces.
  add_rectangle(w, w.add_wall("entry", kw, 1.0, 0.0), Vec3::Zero(), Vec3(0, c.width, 0),
                Vec3(0, 0, entry_top));
  add_rectangle(w, w.add_wall("far", kw, 1.0, 0.0), Vec3(c.length, 0, 0), Vec3(0, c.width, 0),
                Vec3(0, 0, c.far_top));
  const int ym = w.add_wall("y-", kw, 1.0, 0.0);
  const int yp = w.add_wall("y+", kw, 1.0, 0.0);
  if (slab) {
    add_rectangle(w, ym, Vec3::Zero(), Vec3(c.length, 0, 0), Vec3(0, 0, half));
    add_rectangle(w, yp, Vec3(0, c.width, 0), Vec3(c.length, 0, 0), Vec3(0, 0, half));
  } else {
    w.add_plane(ym, "y-", Vec3::Zero(), Vec3::UnitY());
    w.add_plane(yp, "y+", Vec3(0, c.width, 0), -Vec3::UnitY());
  }
}

}  // namespace rockcut
