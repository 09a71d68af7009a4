#include "core/cutting/active_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace rockcut {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double rad(double deg) { return deg * std::numbers::pi / 180.0; }

// A point of the y-z projection with the x it came from.
struct P {
  double y, z, x;
};

bool before(const P& a, const P& b) {
  if (a.y != b.y) return a.y < b.y;
  if (a.z != b.z) return a.z < b.z;
  return a.x < b.x;
}

// A projected edge. Its ends are stored in a canonical order so that the two triangles
// sharing it compute bit-identical crossings.
struct Edge {
  P a, b;
  Edge(P p, P q) : a(p), b(q) {
    if (before(b, a)) std::swap(a, b);
  }
  bool vertical() const { return !(b.y > a.y); }
  P at(double y) const {
    const double t = (y - a.y) / (b.y - a.y);
    return P{y, a.z + t * (b.z - a.z), a.x + t * (b.x - a.x)};
  }
};

struct Tri {
  P v[3];
  int face;
  double ylo, yhi;
};

// A piece of a rock profile with its value at y (constant where an end is infinite).
struct Piece {
  double ya, yb, za, zb;
  double at(double y) const {
    const bool fa = std::isfinite(ya), fb = std::isfinite(yb);
    if (fa && fb && yb > ya) return za + (zb - za) * (y - ya) / (yb - ya);
    if (fa && !fb) return za;
    if (!fa && fb) return zb;
    return za;
  }
};

void check_profile(const RockProfile& r) {
  if (r.y.empty() || r.y.size() != r.z.size())
    throw std::invalid_argument("rock profile: y and z must be non-empty and of equal size");
  for (std::size_t i = 1; i < r.y.size(); ++i)
    if (!(r.y[i] >= r.y[i - 1]))
      throw std::invalid_argument("rock profile: y must be non-decreasing");
}

std::vector<Piece> pieces(const RockProfile& r) {
  std::vector<Piece> out;
  out.push_back({-kInf, r.y.front(), r.z.front(), r.z.front()});
  for (std::size_t i = 0; i + 1 < r.y.size(); ++i)
    if (r.y[i + 1] > r.y[i]) out.push_back({r.y[i], r.y[i + 1], r.z[i], r.z[i + 1]});
  out.push_back({r.y.back(), kInf, r.z.back(), r.z.back()});
  return out;
}

std::vector<Tri> project_triangles(const CutterGeometry& g) {
  std::vector<Tri> out;
  for (std::size_t f = 0; f < g.faces.size(); ++f)
    for (const auto& t : g.faces[f].triangles) {
      Tri tr;
      for (int i = 0; i < 3; ++i) tr.v[i] = P{t[i].y(), t[i].z(), t[i].x()};
      tr.face = static_cast<int>(f);
      tr.ylo = std::min({tr.v[0].y, tr.v[1].y, tr.v[2].y});
      tr.yhi = std::max({tr.v[0].y, tr.v[1].y, tr.v[2].y});
      out.push_back(tr);
    }
  return out;
}

std::vector<Edge> edges_of(const std::vector<Tri>& tris) {
  std::vector<Edge> out;
  for (const auto& t : tris)
    for (int i = 0; i < 3; ++i) out.emplace_back(t.v[i], t.v[(i + 1) % 3]);
  return out;
}

// A vertical run of one face in a column: z0 < z1, x linear in z.
struct Run {
  double z0, x0, z1, x1;
  int face;
  double x_at(double z) const { return x0 + (x1 - x0) * (z - z0) / (z1 - z0); }
};

// Clips a run to z < h and keeps it if anything is left.
void add_run(std::vector<Run>& runs, P lo, P hi, int face, double h) {
  if (!(hi.z > lo.z) || lo.z >= h) return;
  Run r{lo.z, lo.x, hi.z, hi.x, face};
  if (hi.z > h) {
    r.x1 = r.x_at(h);
    r.z1 = h;
  }
  runs.push_back(r);
}

// Height of the column covered by each face, each z going to the front-most run there
// (the first surface the rock meets when the cutter advances along +x).
void front_most_lengths(const std::vector<Run>& runs, std::vector<double>& len) {
  std::vector<double> zs;
  for (const auto& r : runs) {
    zs.push_back(r.z0);
    zs.push_back(r.z1);
  }
  std::sort(zs.begin(), zs.end());
  for (std::size_t i = 0; i + 1 < zs.size(); ++i) {
    const double dz = zs[i + 1] - zs[i];
    if (!(dz > 0.0)) continue;
    const double zm = 0.5 * (zs[i] + zs[i + 1]);
    int best = -1;
    double best_x = -kInf;
    for (const auto& r : runs)
      if (r.z0 <= zm && zm <= r.z1) {
        const double x = r.x_at(zm);
        if (x > best_x) best_x = x, best = r.face;
      }
    if (best >= 0) len[static_cast<std::size_t>(best)] += dz;
  }
}

// The column y = yc of the projected triangles, below the rock height h.
void column(const std::vector<Tri>& tris, double yc, double h, std::vector<double>& len) {
  std::vector<Run> runs;
  P pts[6];
  for (const auto& t : tris) {
    if (!(t.ylo <= yc && yc <= t.yhi)) continue;
    int n = 0;
    for (int i = 0; i < 3; ++i) {
      if (t.v[i].y == yc) pts[n++] = t.v[i];
      const Edge e(t.v[i], t.v[(i + 1) % 3]);
      if (e.a.y < yc && yc < e.b.y) pts[n++] = e.at(yc);
    }
    if (n < 2) continue;
    const auto [lo, hi] =
        std::minmax_element(pts, pts + n, [](const P& a, const P& b) { return a.z < b.z; });
    add_run(runs, *lo, *hi, t.face, h);
  }
  front_most_lengths(runs, len);
}

struct Sweep {
  std::vector<double> area;  // per face
  double width = 0.0;
};

Sweep sweep_2d(const CutterGeometry& g, const RockProfile& rock) {
  Sweep s;
  s.area.assign(g.faces.size(), 0.0);
  double y = 0.0;
  for (const auto& f : g.faces)
    if (!f.segments.empty()) y = f.segments.front()[0].y();
  const double h = rock.height_at(y);
  std::vector<Run> runs;
  for (std::size_t f = 0; f < g.faces.size(); ++f)
    for (const auto& sg : g.faces[f].segments) {
      P a{sg[0].y(), sg[0].z(), sg[0].x()}, b{sg[1].y(), sg[1].z(), sg[1].x()};
      if (b.z < a.z) std::swap(a, b);
      add_run(runs, a, b, static_cast<int>(f), h);
    }
  // Per metre of thickness: the covered height times 1 m.
  front_most_lengths(runs, s.area);
  s.width = 1.0;
  return s;
}

Sweep sweep_3d(const CutterGeometry& g, const RockProfile& rock) {
  Sweep s;
  s.area.assign(g.faces.size(), 0.0);
  const std::vector<Tri> tris = project_triangles(g);
  if (tris.empty()) return s;
  const std::vector<Edge> edges = edges_of(tris);
  double ylo = kInf, yhi = -kInf, zlo = kInf, zhi = -kInf;
  for (const auto& t : tris)
    for (const auto& v : t.v) {
      ylo = std::min(ylo, v.y), yhi = std::max(yhi, v.y);
      zlo = std::min(zlo, v.z), zhi = std::max(zhi, v.z);
    }

  // Cuts of the y axis: vertices, profile breaks, edge-profile crossings.
  std::vector<double> cuts;
  for (const auto& t : tris)
    for (const auto& v : t.v) cuts.push_back(v.y);
  for (double y : rock.y)
    if (y > ylo && y < yhi) cuts.push_back(y);
  for (const Piece& pc : pieces(rock))
    for (const auto& e : edges) {
      if (e.vertical()) continue;
      const double lo = std::max(pc.ya, e.a.y), hi = std::min(pc.yb, e.b.y);
      if (!(hi > lo)) continue;
      const double d0 = e.at(lo).z - pc.at(lo), d1 = e.at(hi).z - pc.at(hi);
      if (d0 * d1 < 0.0) cuts.push_back(lo + (hi - lo) * d0 / (d0 - d1));
    }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());

  // Below this a covered height is round-off (a second pass in its own groove).
  const double len_eps = 1e-9 * (zhi - zlo);
  const double dy_min = 1e-13 * (yhi - ylo);
  std::vector<double> len(g.faces.size());
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double dy = cuts[k + 1] - cuts[k];
    if (!(dy > dy_min)) continue;
    const double ym = 0.5 * (cuts[k] + cuts[k + 1]);
    std::fill(len.begin(), len.end(), 0.0);
    column(tris, ym, rock.height_at(ym), len);
    double total = 0.0;
    for (std::size_t f = 0; f < len.size(); ++f) {
      s.area[f] += len[f] * dy;
      total += len[f];
    }
    if (total > len_eps) s.width += dy;
  }
  return s;
}

Sweep sweep(const CutterGeometry& g, const RockProfile& rock) {
  check_profile(rock);
  return g.is_2d() ? sweep_2d(g, rock) : sweep_3d(g, rock);
}

}  // namespace

double ac_rectangular(double width, double doc, double side_rake_deg) {
  return width * doc * std::cos(rad(side_rake_deg));
}

double circular_segment_area(double radius, double h) {
  h = std::clamp(h, 0.0, 2.0 * radius);
  const double r = radius, a = r - h;
  return r * r * std::acos(a / r) - a * std::sqrt(std::max(0.0, r * r - a * a));
}

double ac_circular(double diameter, double doc, double back_rake_deg, double side_rake_deg) {
  const double c = std::cos(rad(back_rake_deg));
  return circular_segment_area(0.5 * diameter, doc / c) * c * std::cos(rad(side_rake_deg));
}

AcSplit ac_split_bookkeeping(double diameter, double doc, double chamfer_length,
                             double back_rake_deg, double side_rake_deg) {
  const double r = 0.5 * diameter;
  const double c = std::cos(rad(back_rake_deg)), k = c * std::cos(rad(side_rake_deg));
  const double h = doc / c;
  AcSplit s;
  s.face =
      h > chamfer_length ? circular_segment_area(r - chamfer_length, h - chamfer_length) * k : 0.0;
  s.chamfer = circular_segment_area(r, h) * k - s.face;
  return s;
}

double RockProfile::height_at(double yq) const {
  if (y.empty() || y.size() != z.size())
    throw std::invalid_argument("rock profile: y and z must be non-empty and of equal size");
  const auto k = static_cast<std::size_t>(std::upper_bound(y.begin(), y.end(), yq) - y.begin());
  if (k == 0) return z.front();
  if (k == y.size()) return z.back();
  return Piece{y[k - 1], y[k], z[k - 1], z[k]}.at(yq);
}

double RockProfile::height_left(double yq) const {
  if (y.empty() || y.size() != z.size())
    throw std::invalid_argument("rock profile: y and z must be non-empty and of equal size");
  const auto k = static_cast<std::size_t>(std::lower_bound(y.begin(), y.end(), yq) - y.begin());
  if (k == 0) return z.front();
  if (k == y.size()) return z.back();
  return Piece{y[k - 1], y[k], z[k - 1], z[k]}.at(yq);
}

RockProfile RockProfile::flat(double zs) { return RockProfile{{-kInf, kInf}, {zs, zs}}; }

RockProfile RockProfile::with_groove(double z_surface, const CutterParams& p, double doc,
                                     double y_centre) {
  return flat(z_surface).carved_by(place_cutter(p, doc, 0.0, y_centre, z_surface));
}

RockProfile RockProfile::carved_by(const CutterGeometry& g) const {
  check_profile(*this);
  RockProfile out;
  if (g.is_2d()) {
    double zmin = kInf;
    for (const auto& f : g.faces)
      for (const auto& s : f.segments) zmin = std::min({zmin, s[0].z(), s[1].z()});
    out = *this;
    for (double& v : out.z) v = std::min(v, zmin);
    return out;
  }
  const std::vector<Tri> tris = project_triangles(g);
  if (tris.empty()) return *this;
  std::vector<Edge> edges;
  for (const auto& e : edges_of(tris))
    if (!e.vertical()) edges.push_back(e);
  double ylo = kInf, yhi = -kInf;
  for (const auto& t : tris) ylo = std::min(ylo, t.ylo), yhi = std::max(yhi, t.yhi);

  // The cutter's lower outline is the lowest projected edge; its left and right limits
  // differ at the vertical walls of the groove (e.g. a rectangular cutter's sides).
  auto outline = [&](double yq, bool left) {
    double zq = kInf;
    for (const auto& e : edges) {
      const bool in = left ? (e.a.y < yq && yq <= e.b.y) : (e.a.y <= yq && yq < e.b.y);
      if (in) zq = std::min(zq, e.at(yq).z);
    }
    return zq;
  };

  // The old profile is linear between its breaks, and the outline between projected
  // vertices (the cutters are convex), so min(old, outline) needs only these breaks
  // and the crossings between them.
  std::vector<double> breaks;
  for (const auto& t : tris)
    for (const auto& v : t.v) breaks.push_back(v.y);
  for (double yv : y)
    if (yv >= ylo && yv <= yhi) breaks.push_back(yv);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());

  auto push = [&out](double yv, double zv) {
    if (!out.y.empty() && out.y.back() == yv && out.z.back() == zv) return;
    out.y.push_back(yv);
    out.z.push_back(zv);
  };
  for (std::size_t i = 0; i < y.size(); ++i)
    if (y[i] < ylo) push(y[i], z[i]);
  double prev_diff = kInf;  // old - outline just right of the previous break
  double prev_y = -kInf;
  for (double yb : breaks) {
    const double old_l = height_left(yb), old_r = height_at(yb);
    const double cut_l = outline(yb, true), cut_r = outline(yb, false);
    const double diff_l = old_l - cut_l;
    if (std::isfinite(prev_diff) && std::isfinite(diff_l) && prev_diff * diff_l < 0.0) {
      const double yc = prev_y + (yb - prev_y) * prev_diff / (prev_diff - diff_l);
      push(yc, height_at(yc));
    }
    push(yb, std::min(old_l, cut_l));
    push(yb, std::min(old_r, cut_r));
    prev_diff = old_r - cut_r;
    prev_y = yb;
  }
  for (std::size_t i = 0; i < y.size(); ++i)
    if (y[i] > yhi) push(y[i], z[i]);
  return out;
}

ActiveSurface active_surface(const CutterGeometry& g, const RockProfile& rock) {
  const Sweep s = sweep(g, rock);
  ActiveSurface a;
  for (std::size_t f = 0; f < g.faces.size(); ++f) {
    a.per_face[g.faces[f].name] += s.area[f];
    a.total += s.area[f];
  }
  return a;
}

double groove_width(const CutterGeometry& g, const RockProfile& rock) {
  return sweep(g, rock).width;
}

double mean_doc(const CutterGeometry& g, const RockProfile& rock) {
  const Sweep s = sweep(g, rock);
  double total = 0.0;
  for (double v : s.area) total += v;
  return s.width > 0.0 ? total / s.width : 0.0;
}

}  // namespace rockcut
