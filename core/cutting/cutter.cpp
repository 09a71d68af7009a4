#include "core/cutting/cutter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace rockcut {

namespace {

double rad(double deg) { return deg * std::numbers::pi / 180.0; }

std::string mm(double m) {
  std::ostringstream s;
  s << m * 1e3 << " mm";
  return s.str();
}

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("cutter: " + what); }

// Collects named faces. Every cutter built here is convex, so one interior point is
// enough to wind each triangle (and order each segment) with its normal pointing out.
class FaceBuilder {
 public:
  explicit FaceBuilder(const Vec3& interior) : interior_(interior) {}

  void triangle(const std::string& name, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = (b - a).cross(c - a);
    const double scale = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), 1e-300});
    if (n.norm() <= 1e-12 * scale) return;  // degenerate (collinear corner of a polygon)
    const Vec3 centroid = (a + b + c) / 3.0;
    if (n.dot(centroid - interior_) >= 0.0)
      face(name).triangles.push_back({a, b, c});
    else
      face(name).triangles.push_back({a, c, b});
  }

  // A quad a-b-c-d (in order around it) as two triangles.
  void quad(const std::string& name, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    triangle(name, a, b, c);
    triangle(name, a, c, d);
  }

  // Segments in the x-z plane; the left normal of a->b is (-t.z, 0, t.x).
  void segment(const std::string& name, const Vec3& a, const Vec3& b) {
    if ((b - a).norm() <= 0.0) return;
    const Vec3 t = b - a;
    const Vec3 n(-t.z(), 0.0, t.x());
    if (n.dot(0.5 * (a + b) - interior_) >= 0.0)
      face(name).segments.push_back({a, b});
    else
      face(name).segments.push_back({b, a});
  }

  CutterGeometry finish() {
    CutterGeometry g;
    for (auto& f : faces_)
      if (!f.triangles.empty() || !f.segments.empty()) g.faces.push_back(std::move(f));
    g.lowest_point = reference_lowest_point(g);
    return g;
  }

 private:
  CutterFace& face(const std::string& name) {
    for (auto& f : faces_)
      if (f.name == name) return f;
    faces_.push_back(CutterFace{name, {}, {}});
    return faces_.back();
  }

  // The front-most of the lowest vertices, on the plane of symmetry y = 0: the cutting
  // edge of a sharp cutter, the front of a wear flat.
  static Vec3 reference_lowest_point(const CutterGeometry& g) {
    double zmin = std::numeric_limits<double>::infinity();
    double lo = zmin, hi = -zmin;
    auto visit = [&](auto&& fn) {
      for (const auto& f : g.faces) {
        for (const auto& t : f.triangles)
          for (const auto& v : t) fn(v);
        for (const auto& s : f.segments)
          for (const auto& v : s) fn(v);
      }
    };
    visit([&](const Vec3& v) {
      zmin = std::min(zmin, v.z());
      lo = std::min(lo, v.minCoeff());
      hi = std::max(hi, v.maxCoeff());
    });
    const double tol = 1e-9 * (hi - lo);
    double xmax = -std::numeric_limits<double>::infinity();
    visit([&](const Vec3& v) {
      if (v.z() <= zmin + tol) xmax = std::max(xmax, v.x());
    });
    return Vec3(xmax, 0.0, zmin);
  }

  Vec3 interior_;
  std::vector<CutterFace> faces_;
};

void check_edge_name(const CutterParams& p) {
  if (p.edge != "sharp" && p.edge != "chamfered" && p.edge != "blunt")
    fail("unknown edge '" + p.edge + "' (known: sharp, chamfered, blunt)");
}

// The corner cut of a profile in the face's own frame (face on x = 0, bottom on z = 0,
// body towards -x): the chamfer runs from (0, L) on the face to (-L tan wch, 0) on the
// bottom; a wear flat from (0, l sin wc) to (-l cos wc, 0), which back rake turns into
// a horizontal flat of length l. Sharp: no cut.
struct CornerCut {
  double face_z = 0.0;    // where the cut meets the face
  double bottom_x = 0.0;  // where it meets the bottom (<= 0)
  std::string name;       // "chamfer", "flat" or empty
};

CornerCut corner_cut(const CutterParams& p) {
  CornerCut c;
  if (p.edge == "chamfered") {
    c.face_z = p.chamfer_length;
    c.bottom_x = -p.chamfer_length * std::tan(rad(p.chamfer_angle_deg));
    c.name = "chamfer";
  } else if (p.edge == "blunt") {
    const double wc = rad(p.back_rake_deg);
    c.face_z = p.wearflat_length * std::sin(wc);
    c.bottom_x = -p.wearflat_length * std::cos(wc);
    c.name = "flat";
  }
  return c;
}

void check_corner_cut(const CutterParams& p, double face_height, double depth,
                      const std::string& shape) {
  const CornerCut c = corner_cut(p);
  if (c.face_z >= face_height)
    fail("the " + c.name + " reaches above the face of the " + shape + " cutter (" + mm(c.face_z) +
         " up the face, face height " + mm(face_height) + ")");
  if (-c.bottom_x >= depth)
    fail("the " + c.name + " reaches behind the body of the " + shape + " cutter (" +
         mm(-c.bottom_x) + " back, body depth " + mm(depth) + ")");
}

// ---------------------------------------------------------------------------------------
// Circular: a disc of diameter D and thickness t, optionally with a conical chamfer ring.
class CircularShape final : public CutterShape {
 public:
  std::string name() const override { return "circular"; }
  double max_doc(const CutterParams& p) const override { return p.diameter; }
  std::string max_doc_label() const override { return "diameter"; }

  void validate(const CutterParams& p) const override {
    if (!(p.diameter > 0.0)) fail("circular cutter diameter must be > 0");
    if (!(p.thickness > 0.0)) fail("circular cutter thickness must be > 0");
    if (p.segments < 8) fail("circular cutter needs at least 8 segments");
    if (p.edge == "blunt")
      fail("a blunt (wear flat) edge is modelled on rectangular and polyline2d cutters only");
    if (p.edge == "chamfered") {
      if (!(p.chamfer_length < 0.5 * p.diameter))
        fail("chamfer length " + mm(p.chamfer_length) + " must be below the radius " +
             mm(0.5 * p.diameter));
      check_corner_cut(p, p.diameter, p.thickness, "circular");
    }
  }

  CutterGeometry build(const CutterParams& p) const override {
    const double r = 0.5 * p.diameter, t = p.thickness;
    const int n = p.segments;
    const double wc = rad(p.back_rake_deg);
    const CornerCut cut = corner_cut(p);
    const double face_r = r - cut.face_z;  // chamfer: the face disc shrinks to R - L
    const double ring_x = cut.bottom_x;    // ... and the full radius sits L tan wch back

    // Face's own frame: face on x = 0, centre at height R so that the rim's bottom
    // (angle 0, on y = 0, where a vertex always sits) is at z = 0.
    auto ring = [&](double x, double radius, int k) {
      const double phi = 2.0 * std::numbers::pi * (k % n) / n;
      return rotate_about_y(Vec3(x, radius * std::sin(phi), r - radius * std::cos(phi)), wc);
    };
    const Vec3 front_centre = rotate_about_y(Vec3(0.0, 0.0, r), wc);
    const Vec3 back_centre = rotate_about_y(Vec3(-t, 0.0, r), wc);
    FaceBuilder b(rotate_about_y(Vec3(-0.5 * t, 0.0, r), wc));
    for (int k = 0; k < n; ++k) {
      b.triangle("face", front_centre, ring(0.0, face_r, k), ring(0.0, face_r, k + 1));
      if (!cut.name.empty())
        b.quad(cut.name, ring(0.0, face_r, k), ring(0.0, face_r, k + 1), ring(ring_x, r, k + 1),
               ring(ring_x, r, k));
      b.quad("body", ring(ring_x, r, k), ring(ring_x, r, k + 1), ring(-t, r, k + 1),
             ring(-t, r, k));
      b.triangle("back", back_centre, ring(-t, r, k + 1), ring(-t, r, k));
    }
    return b.finish();
  }
};

// ---------------------------------------------------------------------------------------
// Rectangular: a box W (along y) x H (face height) x thickness, its bottom front edge
// sharp, chamfered or worn flat; the x-z profile extruded along y.
class RectangularShape final : public CutterShape {
 public:
  std::string name() const override { return "rectangular"; }
  double max_doc(const CutterParams& p) const override { return p.height; }
  std::string max_doc_label() const override { return "face height"; }

  void validate(const CutterParams& p) const override {
    if (!(p.width > 0.0) || !(p.height > 0.0) || !(p.thickness > 0.0))
      fail("rectangular cutter width, height and thickness must be > 0");
    if (p.edge == "chamfered" && !(p.chamfer_length < p.height))
      fail("chamfer length " + mm(p.chamfer_length) + " must be below the face height " +
           mm(p.height));
    check_corner_cut(p, p.height, p.thickness, "rectangular");
  }

  CutterGeometry build(const CutterParams& p) const override {
    const double w = p.width, h = p.height, t = p.thickness;
    const double wc = rad(p.back_rake_deg);
    const CornerCut cut = corner_cut(p);
    // Profile (face frame) and the name of the edge leaving each vertex.
    const std::vector<std::pair<double, double>> xz = {
        {0.0, cut.face_z}, {0.0, h}, {-t, h}, {-t, 0.0}, {cut.bottom_x, 0.0}};
    const std::vector<std::string> edge_name = {"face", "top", "back", "bottom",
                                                cut.name.empty() ? "bottom" : cut.name};
    auto at = [&](std::size_t i, double y) {
      return rotate_about_y(Vec3(xz[i].first, y, xz[i].second), wc);
    };
    FaceBuilder b(rotate_about_y(Vec3(-0.5 * t, 0.0, 0.5 * h), wc));
    const double y0 = -0.5 * w, y1 = 0.5 * w;
    double cx = 0.0, cz = 0.0;
    for (const auto& [x, z] : xz) cx += x, cz += z;
    cx /= static_cast<double>(xz.size());
    cz /= static_cast<double>(xz.size());
    for (std::size_t i = 0; i < xz.size(); ++i) {
      const std::size_t j = (i + 1) % xz.size();
      b.quad(edge_name[i], at(i, y0), at(j, y0), at(j, y1), at(i, y1));
      // Side caps fanned from the vertex mean: no sliver where profile points are collinear.
      for (double y : {y0, y1})
        b.triangle("side", rotate_about_y(Vec3(cx, y, cz), wc), at(i, y), at(j, y));
    }
    return b.finish();
  }
};

// ---------------------------------------------------------------------------------------
// 2D polyline in the x-z plane: the face and the bottom (clearance) side, two
// perpendicular segments of length `diameter`, with the corner chamfered or worn flat.
class Polyline2dShape final : public CutterShape {
 public:
  std::string name() const override { return "polyline2d"; }
  double max_doc(const CutterParams& p) const override { return p.diameter; }
  std::string max_doc_label() const override { return "segment length (diameter)"; }

  void validate(const CutterParams& p) const override {
    if (!(p.diameter > 0.0)) fail("polyline2d segment length (diameter) must be > 0");
    if (p.side_rake_deg != 0.0) fail("side rake has no meaning for a 2D (polyline2d) cutter");
    if (p.edge == "chamfered" && !(p.chamfer_length < p.diameter))
      fail("chamfer length " + mm(p.chamfer_length) + " must be below the segment length " +
           mm(p.diameter));
    check_corner_cut(p, p.diameter, p.diameter, "polyline2d");
  }

  CutterGeometry build(const CutterParams& p) const override {
    const double s = p.diameter;
    const double wc = rad(p.back_rake_deg);
    const CornerCut cut = corner_cut(p);
    auto at = [&](double x, double z) { return rotate_about_y(Vec3(x, 0.0, z), wc); };
    FaceBuilder b(at(-0.5 * s, 0.5 * s));
    b.segment("face", at(0.0, s), at(0.0, cut.face_z));
    if (!cut.name.empty()) b.segment(cut.name, at(0.0, cut.face_z), at(cut.bottom_x, 0.0));
    b.segment("bottom", at(cut.bottom_x, 0.0), at(-s, 0.0));
    return b.finish();
  }
};

const std::map<std::string, std::unique_ptr<CutterShape>>& registry() {
  // Built once and never destroyed, so lookups stay valid during static teardown.
  static const auto* shapes = [] {
    auto* m = new std::map<std::string, std::unique_ptr<CutterShape>>();
    auto add = [m](std::unique_ptr<CutterShape> s) {
      const std::string n = s->name();
      m->emplace(n, std::move(s));
    };
    add(std::make_unique<CircularShape>());
    add(std::make_unique<RectangularShape>());
    add(std::make_unique<Polyline2dShape>());
    return m;
  }();
  return *shapes;
}

template <class Fn>
void for_each_vertex(CutterGeometry& g, Fn&& fn) {
  for (auto& f : g.faces) {
    for (auto& t : f.triangles)
      for (auto& v : t) fn(v);
    for (auto& s : f.segments)
      for (auto& v : s) fn(v);
  }
}

}  // namespace

bool CutterGeometry::is_2d() const {
  bool any_segment = false;
  for (const auto& f : faces) {
    if (!f.triangles.empty()) return false;
    any_segment = any_segment || !f.segments.empty();
  }
  return any_segment;
}

Vec3 rotate_about_z(const Vec3& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return Vec3(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
}

Vec3 rotate_about_y(const Vec3& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return Vec3(c * v.x() + s * v.z(), v.y(), -s * v.x() + c * v.z());
}

std::vector<std::string> cutter_shape_names() {
  std::vector<std::string> names;
  for (const auto& [name, shape] : registry()) names.push_back(name);
  return names;
}

const CutterShape& cutter_shape(const std::string& name) {
  const auto& r = registry();
  const auto it = r.find(name);
  if (it == r.end()) {
    std::string known;
    for (const auto& n : cutter_shape_names()) known += (known.empty() ? "" : ", ") + n;
    fail("unknown cutter shape '" + name + "' (known: " + known + ")");
  }
  return *it->second;
}

void validate(const CutterParams& p, double doc) {
  const CutterShape& shape = cutter_shape(p.shape);
  check_edge_name(p);
  if (!(p.back_rake_deg >= 0.0 && p.back_rake_deg < 90.0))
    fail("back rake must be in [0, 90) deg, got " + std::to_string(p.back_rake_deg));
  if (!(p.side_rake_deg >= 0.0 && p.side_rake_deg < 90.0))
    fail("side rake must be in [0, 90) deg, got " + std::to_string(p.side_rake_deg));
  if (!(p.wearflat_length >= 0.0)) fail("wear flat length must be >= 0");
  if (p.edge == "chamfered") {
    if (!(p.chamfer_angle_deg > 0.0 && p.chamfer_angle_deg < 90.0))
      fail("chamfer angle must be in (0, 90) deg, got " + std::to_string(p.chamfer_angle_deg));
    if (!(p.chamfer_length > 0.0)) fail("chamfer length must be > 0");
  }
  shape.validate(p);
  if (!(doc > 0.0)) fail("depth of cut (doc) must be > 0, got " + mm(doc));
  if (!(doc < shape.max_doc(p)))
    fail("depth of cut (doc) " + mm(doc) + " must be below the " + p.shape + " cutter's " +
         shape.max_doc_label() + " " + mm(shape.max_doc(p)));
}

CutterGeometry place_cutter(const CutterParams& p, double doc, double x_lowest, double y_centre,
                            double z_surface) {
  validate(p, doc);
  CutterGeometry g = cutter_shape(p.shape).build(p);
  const Vec3 pivot = g.lowest_point;
  const Vec3 target(x_lowest, y_centre, z_surface - doc);
  const double ws = rad(p.side_rake_deg);
  // Side rake turns the cutter about the vertical through its lowest point, which
  // therefore stays the lowest point.
  for_each_vertex(g, [&](Vec3& v) { v = target + rotate_about_z(v - pivot, ws); });
  g.lowest_point = target;
  return g;
}

int add_cutter_wall(WallSet& walls, const CutterGeometry& g, const std::string& name,
                    double normal_stiffness, double kn_ks, double friction) {
  const int w = walls.add_wall(name, normal_stiffness, kn_ks, friction);
  for (const auto& f : g.faces) {
    for (const auto& t : f.triangles) walls.add_triangle(w, f.name, t[0], t[1], t[2]);
    for (const auto& s : f.segments) walls.add_segment(w, f.name, s[0], s[1]);
  }
  return w;
}

}  // namespace rockcut
