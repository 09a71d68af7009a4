// Cutter geometry (brief section 5): the shape registry, parameter checks, placement at
// the depth of cut for every shape/edge/rake combination, rake conventions, outward
// winding, and the wall a cutter becomes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

#include "core/cutting/cutter.h"
#include "core/engine/walls.h"

namespace rockcut {
namespace {

double rad(double deg) { return deg * std::numbers::pi / 180.0; }

template <class Fn>
void for_each_vertex(const CutterGeometry& g, Fn&& fn) {
  for (const auto& f : g.faces) {
    for (const auto& t : f.triangles)
      for (const auto& v : t) fn(v);
    for (const auto& s : f.segments)
      for (const auto& v : s) fn(v);
  }
}

const CutterFace* find_face(const CutterGeometry& g, const std::string& name) {
  for (const auto& f : g.faces)
    if (f.name == name) return &f;
  return nullptr;
}

std::set<std::string> face_names(const CutterGeometry& g) {
  std::set<std::string> s;
  for (const auto& f : g.faces) s.insert(f.name);
  return s;
}

CutterParams params(const std::string& shape, const std::string& edge, double wc, double ws) {
  CutterParams p;
  p.shape = shape;
  p.edge = edge;
  p.back_rake_deg = wc;
  p.side_rake_deg = ws;
  if (shape == "rectangular") p.thickness = 10e-3;  // the study's rectangular cutter
  if (edge == "blunt") p.wearflat_length = shape == "polyline2d" ? 1.5e-3 : 1e-3;
  return p;
}

std::string message_of(const CutterParams& p, double doc) {
  try {
    validate(p, doc);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CutterRegistry, KnowsTheThreeShapes) {
  for (const std::string name : {"circular", "rectangular", "polyline2d"})
    EXPECT_EQ(cutter_shape(name).name(), name);
}

TEST(CutterRegistry, UnknownShapeListsKnownOnes) {
  try {
    cutter_shape("hexagonal");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("hexagonal"), std::string::npos) << m;
    for (const char* n : {"circular", "rectangular", "polyline2d"})
      EXPECT_NE(m.find(n), std::string::npos) << m;
  }
  CutterParams p;
  p.shape = "hexagonal";
  EXPECT_THROW(place_cutter(p, 1e-3, 0, 0, 0), std::invalid_argument);
}

TEST(CutterValidation, RefusesBadParametersWithClearMessages) {
  CutterParams p;
  EXPECT_EQ(message_of(p, 1e-3), "");
  EXPECT_NE(message_of(p, 13e-3).find("diameter"), std::string::npos);
  EXPECT_NE(message_of(p, 20e-3).find("doc"), std::string::npos);
  EXPECT_NE(message_of(p, 0.0).find("doc"), std::string::npos);
  EXPECT_NE(message_of(params("rectangular", "sharp", 15, 0), 10e-3).find("height"),
            std::string::npos);

  CutterParams q = p;
  q.side_rake_deg = 90;
  EXPECT_NE(message_of(q, 1e-3).find("side rake"), std::string::npos) << message_of(q, 1e-3);
  q.side_rake_deg = -5;
  EXPECT_NE(message_of(q, 1e-3).find("side rake"), std::string::npos);
  q = p;
  q.back_rake_deg = 90;
  EXPECT_NE(message_of(q, 1e-3).find("back rake"), std::string::npos);

  q = p;
  q.edge = "chamfered";
  EXPECT_EQ(message_of(q, 1e-3), "");
  q.chamfer_angle_deg = 90;
  EXPECT_NE(message_of(q, 1e-3).find("chamfer angle"), std::string::npos);
  q.chamfer_angle_deg = 0;
  EXPECT_NE(message_of(q, 1e-3).find("chamfer angle"), std::string::npos);
  q.chamfer_angle_deg = 45;
  q.chamfer_length = 6.5e-3;
  EXPECT_NE(message_of(q, 1e-3).find("radius"), std::string::npos);

  q = p;
  q.edge = "worn";
  EXPECT_NE(message_of(q, 1e-3).find("edge"), std::string::npos);
  q.edge = "blunt";  // a wear flat is a rectangular / 2D cutter feature here
  EXPECT_NE(message_of(q, 1e-3).find("blunt"), std::string::npos);
  q = params("rectangular", "blunt", 15, 0);
  q.wearflat_length = -1e-3;
  EXPECT_NE(message_of(q, 1e-3).find("wear flat"), std::string::npos);
  q = params("polyline2d", "sharp", 15, 20);
  EXPECT_NE(message_of(q, 1e-3).find("side rake"), std::string::npos);
}

// The lowest vertex sits at z_surface - doc, and the reference point (front of the
// lowest vertices, on the plane of symmetry) at (x_lowest, y_centre).
TEST(CutterPlacement, LowestPointAtDepthForEveryCombination) {
  const double doc = 1.2e-3, x0 = 3e-3, y0 = -2e-3, zs = 8e-3;
  int placed = 0;
  for (const std::string shape : {"circular", "rectangular", "polyline2d"})
    for (const std::string edge : {"sharp", "chamfered", "blunt"})
      for (double wc : {0.0, 15.0, 30.0, 45.0})
        for (double ws : {0.0, 20.0, 40.0}) {
          const CutterParams p = params(shape, edge, wc, ws);
          SCOPED_TRACE(shape + " " + edge + " wc " + std::to_string(wc) + " ws " +
                       std::to_string(ws));
          if ((shape == "circular" && edge == "blunt") || (shape == "polyline2d" && ws != 0)) {
            EXPECT_THROW(place_cutter(p, doc, x0, y0, zs), std::invalid_argument);
            continue;
          }
          const CutterGeometry g = place_cutter(p, doc, x0, y0, zs);
          ++placed;
          EXPECT_EQ(g.is_2d(), shape == "polyline2d");
          EXPECT_LT((g.lowest_point - Vec3(x0, y0, zs - doc)).norm(), 1e-15);
          double zmin = std::numeric_limits<double>::infinity();
          for_each_vertex(g, [&](const Vec3& v) { zmin = std::min(zmin, v.z()); });
          EXPECT_NEAR(zmin, zs - doc, 1e-15);
          // Undo the side rake about the lowest point: the lowest vertices then lie
          // behind x0, touch it, and are symmetric about y0.
          double xmax = -1, ylo = 1, yhi = -1;
          for_each_vertex(g, [&](const Vec3& v) {
            if (v.z() > zmin + 1e-12) return;
            const Vec3 u = rotate_about_z(v - g.lowest_point, -rad(ws));
            EXPECT_LE(u.x(), 1e-12);
            xmax = std::max(xmax, u.x());
            ylo = std::min(ylo, u.y());
            yhi = std::max(yhi, u.y());
          });
          EXPECT_NEAR(xmax, 0.0, 1e-12);
          EXPECT_NEAR(ylo + yhi, 0.0, 1e-12);
        }
  EXPECT_EQ(placed, 3 * 4 * 3 + 2 * 4 * 3 + 3 * 4);
}

TEST(CutterPlacement, CuttingFaceNormalFollowsBackAndSideRake) {
  for (const std::string shape : {"circular", "rectangular", "polyline2d"})
    for (const std::string edge : {"sharp", "chamfered"})
      for (double wc : {0.0, 15.0, 30.0, 45.0})
        for (double ws : {0.0, 20.0, 40.0}) {
          if (shape == "polyline2d" && ws != 0) continue;
          const CutterGeometry g = place_cutter(params(shape, edge, wc, ws), 1e-3, 0, 0, 0);
          const Vec3 expected =
              rotate_about_z(Vec3(std::cos(rad(wc)), 0.0, -std::sin(rad(wc))), rad(ws));
          const CutterFace* f = find_face(g, "face");
          ASSERT_NE(f, nullptr);
          for (const auto& t : f->triangles)
            EXPECT_LT(((t[1] - t[0]).cross(t[2] - t[0]).normalized() - expected).norm(), 1e-12);
          for (const auto& s : f->segments) {
            const Vec3 d = (s[1] - s[0]).normalized();
            EXPECT_LT((Vec3(-d.z(), 0.0, d.x()) - expected).norm(), 1e-12);
          }
        }
}

// Consistent outward winding: the surface closes (sum of area vectors is zero), every
// normal points away from the body, and the divergence-theorem volume is the solid's.
TEST(CutterFaces, TrianglesAreWoundOutwardAndClose) {
  struct Case {
    CutterParams p;
    double volume;
  };
  const double t = 8e-3, r = 6.5e-3;
  const int n = 96;
  const double disc = 0.5 * n * r * r * std::sin(2 * std::numbers::pi / n);  // faceted
  std::vector<Case> cases;
  cases.push_back({params("circular", "sharp", 15, 20), disc * t});
  CutterParams rect = params("rectangular", "sharp", 30, 10);
  cases.push_back({rect, 10e-3 * 10e-3 * 10e-3});
  CutterParams cham = params("rectangular", "chamfered", 15, 0);
  cases.push_back({cham, 10e-3 * (1e-4 - 0.5 * 0.5e-3 * 0.5e-3)});
  CutterParams blunt = params("rectangular", "blunt", 15, 0);  // flat corner l s by l c
  cases.push_back({blunt, 10e-3 * (1e-4 - 0.5 * 1e-6 * std::sin(rad(15)) * std::cos(rad(15)))});
  cases.push_back({params("rectangular", "blunt", 0, 0), 1e-6});
  CutterParams circ_cham = params("circular", "chamfered", 30, 0);
  cases.push_back({circ_cham, -1});
  for (const auto& c : cases) {
    SCOPED_TRACE(c.p.shape + " " + c.p.edge);
    const CutterGeometry g = place_cutter(c.p, 1e-3, 1e-3, 2e-3, 5e-3);
    Vec3 centre = Vec3::Zero();
    int nv = 0;
    for_each_vertex(g, [&](const Vec3& v) { centre += v, ++nv; });
    centre /= nv;
    Vec3 area = Vec3::Zero();
    double volume = 0.0, total_area = 0.0;
    for (const auto& f : g.faces)
      for (const auto& tr : f.triangles) {
        const Vec3 a = tr[0] - centre, b = tr[1] - centre, cc = tr[2] - centre;
        const Vec3 nrm = (b - a).cross(cc - a);
        EXPECT_GT(nrm.dot((a + b + cc) / 3.0), 0.0) << f.name;
        area += 0.5 * nrm;
        total_area += 0.5 * nrm.norm();
        volume += a.dot(b.cross(cc)) / 6.0;
      }
    EXPECT_LT(area.norm(), 1e-12 * total_area);
    const double expected = c.volume > 0 ? c.volume : std::numbers::pi * r * r * t;
    EXPECT_NEAR(volume, expected, (c.volume > 0 ? 1e-9 : 0.01) * expected);
  }
}

// A wall touches a ball at one point, that of its nearest face (core/engine/simulation.cpp):
// exact for a convex body only, so every shape must be one. Each vertex lies on or
// behind the plane of every triangle (3D) or the line of every segment (2D).
TEST(CutterFaces, EveryShapeIsConvex) {
  std::vector<CutterParams> cases;
  for (const char* edge : {"sharp", "chamfered"}) cases.push_back(params("circular", edge, 25, 10));
  for (const char* edge : {"sharp", "chamfered", "blunt"}) {
    cases.push_back(params("rectangular", edge, 15, 20));
    cases.push_back(params("polyline2d", edge, 20, 0));
  }
  for (const CutterParams& p : cases) {
    SCOPED_TRACE(p.shape + " " + p.edge);
    const CutterGeometry g = place_cutter(p, 1e-3, 1e-3, 2e-3, 5e-3);
    int planes = 0;
    for (const auto& f : g.faces) {
      for (const auto& tr : f.triangles) {
        const Vec3 n = (tr[1] - tr[0]).cross(tr[2] - tr[0]).normalized();
        for_each_vertex(g, [&](const Vec3& v) { ASSERT_LE((v - tr[0]).dot(n), 1e-12) << f.name; });
        ++planes;
      }
      for (const auto& sg : f.segments) {
        const Vec3 t = sg[1] - sg[0];
        const Vec3 n = Vec3(-t.z(), 0.0, t.x()).normalized();  // the outward left normal
        for_each_vertex(g, [&](const Vec3& v) { ASSERT_LE((v - sg[0]).dot(n), 1e-12) << f.name; });
        ++planes;
      }
    }
    EXPECT_GE(planes, 2);  // a 2D polyline is open: two segments at least
  }
}

TEST(CutterFaces, NamesPerShapeAndEdge) {
  using S = std::set<std::string>;
  EXPECT_EQ(face_names(place_cutter(params("circular", "sharp", 15, 0), 1e-3, 0, 0, 0)),
            (S{"face", "body", "back"}));
  EXPECT_EQ(face_names(place_cutter(params("circular", "chamfered", 15, 0), 1e-3, 0, 0, 0)),
            (S{"face", "chamfer", "body", "back"}));
  EXPECT_EQ(face_names(place_cutter(params("rectangular", "sharp", 15, 0), 1e-3, 0, 0, 0)),
            (S{"face", "top", "back", "bottom", "side"}));
  EXPECT_EQ(face_names(place_cutter(params("rectangular", "blunt", 15, 0), 1e-3, 0, 0, 0)),
            (S{"face", "flat", "top", "back", "bottom", "side"}));
  EXPECT_EQ(face_names(place_cutter(params("polyline2d", "sharp", 15, 0), 1e-3, 0, 0, 0)),
            (S{"face", "bottom"}));
  EXPECT_EQ(face_names(place_cutter(params("polyline2d", "chamfered", 15, 0), 1e-3, 0, 0, 0)),
            (S{"face", "chamfer", "bottom"}));
}

// A wear flat is horizontal, at the depth of cut, and l long along the cut, whatever
// the back rake.
TEST(CutterGeometry, WearFlatStaysHorizontalWithItsLength) {
  const double doc = 1e-3, zs = 0.0;
  for (const std::string shape : {"rectangular", "polyline2d"})
    for (double wc : {0.0, 15.0, 30.0, 45.0})
      for (double l : {0.25e-3, 0.5e-3, 2e-3}) {
        CutterParams p = params(shape, "blunt", wc, 0);
        p.wearflat_length = l;
        const CutterGeometry g = place_cutter(p, doc, 0, 0, zs);
        const CutterFace* f = find_face(g, "flat");
        ASSERT_NE(f, nullptr);
        double xlo = 1, xhi = -1;
        auto visit = [&](const Vec3& v) {
          EXPECT_NEAR(v.z(), zs - doc, 1e-15);
          xlo = std::min(xlo, v.x());
          xhi = std::max(xhi, v.x());
        };
        for (const auto& t : f->triangles)
          for (const auto& v : t) visit(v);
        for (const auto& s : f->segments)
          for (const auto& v : s) visit(v);
        EXPECT_NEAR(xhi, 0.0, 1e-15);
        EXPECT_NEAR(xhi - xlo, l, 1e-15);
      }
}

// Chamfer: the face disc shrinks to R - L and the chamfer's outer edge sits L tan wch
// behind the face plane (back rake 0 keeps the face on a plane x = const).
TEST(CutterGeometry, CircularChamferDimensions) {
  CutterParams p = params("circular", "chamfered", 0, 0);
  p.chamfer_length = 0.5e-3;
  p.chamfer_angle_deg = 30;
  const CutterGeometry g = place_cutter(p, 1e-3, 0, 0, 0);
  const double r = 6.5e-3, zc = -1e-3 + r;  // the outer rim's bottom is the lowest point
  const double setback = 0.5e-3 * std::tan(rad(30));
  double face_r = 0, face_x = -1, outer_x = 1, outer_r = 0;
  for (const auto& t : find_face(g, "face")->triangles)
    for (const auto& v : t) {
      face_r = std::max(face_r, std::hypot(v.y(), v.z() - zc));
      face_x = std::max(face_x, v.x());
    }
  for (const auto& t : find_face(g, "chamfer")->triangles)
    for (const auto& v : t) {
      const double rr = std::hypot(v.y(), v.z() - zc);
      if (rr > outer_r) outer_r = rr, outer_x = v.x();
    }
  EXPECT_NEAR(face_r, r - 0.5e-3, 1e-12);
  EXPECT_NEAR(face_x, setback, 1e-12);
  EXPECT_NEAR(outer_r, r, 1e-12);
  EXPECT_NEAR(outer_x, 0.0, 1e-12);
}

TEST(CutterWall, AddCutterWallKeepsFaceNamesAndNormals) {
  for (const std::string shape : {"circular", "rectangular", "polyline2d"}) {
    const CutterGeometry g = place_cutter(params(shape, "chamfered", 15, 0), 1e-3, 0, 0, 0);
    WallSet walls;
    walls.add_wall("floor", 1e8, 1.0, 0.0);
    const int w = add_cutter_wall(walls, g, "cutter", 2e8, 2.0, 0.3);
    ASSERT_EQ(w, 1);
    const Wall& wall = walls.walls()[1];
    EXPECT_EQ(wall.name, "cutter");
    EXPECT_DOUBLE_EQ(wall.normal_stiffness, 2e8);
    EXPECT_DOUBLE_EQ(wall.friction, 0.3);
    std::size_t expected = 0;
    for (const auto& f : g.faces) expected += f.triangles.size() + f.segments.size();
    ASSERT_EQ(wall.faces.size(), expected);
    std::set<std::string> names;
    for (int fi : wall.faces) {
      const WallFace& f = walls.faces()[static_cast<std::size_t>(fi)];
      EXPECT_EQ(f.wall, w);
      EXPECT_EQ(f.kind, shape == "polyline2d" ? FaceKind::Segment : FaceKind::Triangle);
      names.insert(f.name);
      if (f.name == "face") {
        EXPECT_LT((f.normal - Vec3(std::cos(rad(15)), 0, -std::sin(rad(15)))).norm(), 1e-12);
      }
      // The rock sees a rake of wc + wch on the chamfer (a straight one: not circular).
      if (f.name == "chamfer" && shape != "circular") {
        EXPECT_LT((f.normal - Vec3(std::cos(rad(60)), 0, -std::sin(rad(60)))).norm(), 1e-12)
            << shape;
      }
    }
    EXPECT_EQ(names, face_names(g));
  }
}

}  // namespace
}  // namespace rockcut
