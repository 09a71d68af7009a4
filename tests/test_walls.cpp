// Ball-wall contacts (brief section 2): the linear law with the wall's stiffness in
// series with the ball's, the closest-point geometry of triangles and segments, the
// force each face reports, friction (and its absence) on sliding balls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "core/base/random.h"
#include "core/engine/contact_linear.h"
#include "core/engine/simulation.h"
#include "core/engine/walls.h"
#include "tests/support.h"

namespace rockcut {
namespace {

constexpr double kEc = 4.0e9;  // Pa: 3D ball kn = 4 R Ec, 2D ball kn = 2 t Ec
constexpr double kR = 1e-3;    // ball radius, m

SimulationParams clean_params(double friction = 0.5) {
  return testing_support::hand_check_params(kEc, 3.0, friction);
}

using testing_support::prescribe;

// --- planes ---------------------------------------------------------------------------

TEST(Walls, BallPlaneForceIsSeriesStiffnessTimesOverlap) {
  // kn_ball = 4 R Ec = 1.6e7 N/m, kn_wall = 1e7 N/m: K = 1.6e7 * 1e7 / 2.6e7 = 6.1538e6 N/m.
  // Overlap 1 um: 6.1538 N on the ball along the plane normal, the opposite on the face.
  const double overlap = 1e-6, k = 1.6e7 * 1e7 / 2.6e7;
  const Vec3 n = Vec3(0.2, -0.3, 1.0).normalized();
  const Vec3 p0(1e-3, 2e-3, -1e-3);
  const Vec3 along = n.cross(Vec3::UnitX()).normalized();  // in the plane
  Simulation<Space3D> sim(clean_params());
  sim.add_particle(p0 + (kR - overlap) * n + 3e-3 * along, kR);
  const int w = sim.walls().add_wall("floor", 1e7, 1.0, 0.5);
  const int f = sim.walls().add_plane(w, "floor", p0, n);
  sim.step();
  const Vec3 expected = k * overlap * n;
  EXPECT_LT((sim.particles().force[0] - expected).norm(), 1e-9 * expected.norm());
  EXPECT_LT((sim.walls().faces()[static_cast<std::size_t>(f)].force + expected).norm(),
            1e-9 * expected.norm());
  EXPECT_LT((sim.walls().wall_force(w) + expected).norm(), 1e-9 * expected.norm());
}

TEST(Walls, BallPlaneForce2D) {
  // 2D: kn_ball = 2 t Ec = 8e9 N/m, kn_wall = 4e9 N/m: K = 32e18 / 12e9 = 2.6667e9 N/m.
  const double overlap = 1e-7, k = 8e9 * 4e9 / 12e9;
  const Vec3 n(0.6, 0.0, 0.8);
  Simulation<Plane2D> sim(clean_params());
  sim.add_particle((kR - overlap) * n + Vec3(0.8, 0, -0.6) * 1e-3, kR);
  const int w = sim.walls().add_wall("side", 4e9, 1.0, 0.5);
  sim.walls().add_plane(w, "side", Vec3::Zero(), n);
  sim.step();
  const Vec3 expected = k * overlap * n;
  EXPECT_LT((sim.particles().force[0] - expected).norm(), 1e-9 * expected.norm());
  EXPECT_LT((sim.walls().wall_force(w) + expected).norm(), 1e-9 * expected.norm());
}

TEST(Walls, BallOffTheWallFeelsNothing) {
  Simulation<Space3D> sim(clean_params());
  sim.add_particle(Vec3(0, 0, kR + 1e-7), kR);  // 0.1 um above the floor, inside the skin
  sim.add_particle(Vec3(0, 0, 0.02), kR);       // far away
  const int w = sim.walls().add_wall("floor", 1e7, 1.0, 0.5);
  sim.walls().add_plane(w, "floor", Vec3::Zero(), Vec3::UnitZ());
  const int t = sim.walls().add_wall("tri", 1e7, 1.0, 0.5);
  sim.walls().add_triangle(t, "tri", Vec3(-1e-3, 5e-3, 0), Vec3(1e-3, 5e-3, 0), Vec3(0, 7e-3, 0));
  sim.particles().v[0] = Vec3(1e-3, 0, 0);
  sim.run(3);
  EXPECT_EQ(sim.particles().force[0], Vec3::Zero());
  EXPECT_EQ(sim.particles().force[1], Vec3::Zero());
  EXPECT_EQ(sim.walls().wall_force(w), Vec3::Zero());
  EXPECT_EQ(sim.walls().wall_force(t), Vec3::Zero());
  EXPECT_EQ(sim.strain_energy(), 0.0);
}

// --- triangles --------------------------------------------------------------------------

// Triangle a = 0, b = (4, 0, 0) mm, c = (0, 4, 0) mm. A ball at distance R - overlap from
// the closest point q of the triangle, along the unit vector m, gets K overlap m.
struct TriangleCase {
  std::string name;
  Vec3 closest;  // by hand, mm
  Vec3 direction;
};

class TriangleContact : public ::testing::TestWithParam<TriangleCase> {};

TEST_P(TriangleContact, ForceFromClosestPoint) {
  const TriangleCase& tc = GetParam();
  const Vec3 a = Vec3::Zero(), b(4e-3, 0, 0), c(0, 4e-3, 0);
  const Vec3 q = tc.closest * 1e-3;
  const Vec3 m = tc.direction.normalized();
  const double overlap = 1e-6, k = 1.6e7 * 1e7 / 2.6e7;
  const Vec3 x = q + (kR - overlap) * m;
  EXPECT_LT((closest_point_on_triangle(x, a, b, c) - q).norm(), 1e-15) << tc.name;

  Simulation<Space3D> sim(clean_params());
  sim.add_particle(x, kR);
  const int w = sim.walls().add_wall("cutter", 1e7, 1.0, 0.5);
  const int f = sim.walls().add_triangle(w, "face", a, b, c);
  sim.step();
  const Vec3 expected = k * overlap * m;
  EXPECT_LT((sim.particles().force[0] - expected).norm(), 1e-9 * expected.norm()) << tc.name;
  EXPECT_LT((sim.walls().faces()[static_cast<std::size_t>(f)].force + expected).norm(),
            1e-9 * expected.norm())
      << tc.name;
  // The force passes through the ball centre: no moment.
  EXPECT_LT(sim.particles().moment[0].norm(), 1e-12 * expected.norm() * kR) << tc.name;
}

INSTANTIATE_TEST_SUITE_P(
    Walls, TriangleContact,
    ::testing::Values(
        // Inside the face region: the foot of the perpendicular, along the face normal.
        TriangleCase{"face_above", Vec3(1, 1, 0), Vec3(0, 0, 1)},
        TriangleCase{"face_below", Vec3(1, 1, 0), Vec3(0, 0, -1)},
        // Beyond edge bc (x + y = 4): the projection (2+e, 2+e) falls outside; the closest
        // point of the edge is (2, 2, 0), the force comes from there, obliquely.
        TriangleCase{"edge_bc", Vec3(2, 2, 0), Vec3(1, 1, 1)},
        // Beyond edge ab (y = 0).
        TriangleCase{"edge_ab", Vec3(1.5, 0, 0), Vec3(0, -1, 2)},
        // Vertex regions: ab.(x-a) <= 0 and ac.(x-a) <= 0 for a, and likewise for b and c.
        TriangleCase{"vertex_a", Vec3(0, 0, 0), Vec3(-1, -2, 1)},
        TriangleCase{"vertex_b", Vec3(4, 0, 0), Vec3(1, -0.5, 0.5)},
        TriangleCase{"vertex_c", Vec3(0, 4, 0), Vec3(-0.5, 1, -1)}),
    [](const ::testing::TestParamInfo<TriangleCase>& info) { return info.param.name; });

// --- one contact per ball and wall ------------------------------------------------------

// Faces side by side all reach a ball near their shared edge or vertex; a wall is a
// convex body, so it touches the ball once, through its nearest face.
TEST(Walls, ABallOverAFanCentreTouchesTheWallOnce) {
  // 96 triangles round the origin in the plane z = 0 (a cutter's face): a ball above the
  // shared vertex, and one above the edge between two of them, each get K overlap along
  // z, reported by one face, and the time step of a single plane.
  const double overlap = 1e-6, k = 1.6e7 * 1e7 / 2.6e7;
  const int n = 96;
  const double phi = 2.0 * std::numbers::pi / n;
  const std::vector<Vec3> ball_above = {
      Vec3::Zero(), Vec3(2e-3 * std::cos(5 * phi), 2e-3 * std::sin(5 * phi), 0)};
  for (const Vec3& above : ball_above) {
    Simulation<Space3D> sim(clean_params());
    sim.add_particle(above + Vec3(0, 0, kR - overlap), kR);
    const int w = sim.walls().add_wall("cutter", 1e7, 1.0, 0.5);
    for (int f = 0; f < n; ++f)
      sim.walls().add_triangle(w, "face", Vec3::Zero(),
                               4e-3 * Vec3(std::cos(f * phi), std::sin(f * phi), 0),
                               4e-3 * Vec3(std::cos((f + 1) * phi), std::sin((f + 1) * phi), 0));
    sim.step();
    const Vec3 expected = k * overlap * Vec3::UnitZ();
    EXPECT_LT((sim.particles().force[0] - expected).norm(), 1e-9 * expected.norm());
    EXPECT_LT((sim.walls().wall_force(w) + expected).norm(), 1e-9 * expected.norm());
    int loaded = 0;
    for (const WallFace& f : sim.walls().faces()) loaded += f.force.norm() > 0.0;
    EXPECT_EQ(loaded, 1);

    Simulation<Space3D> plane(clean_params());
    plane.add_particle(above + Vec3(0, 0, kR - overlap), kR);
    plane.walls().add_plane(plane.walls().add_wall("floor", 1e7, 1.0, 0.5), "floor", Vec3::Zero(),
                            Vec3::UnitZ());
    plane.step();
    EXPECT_DOUBLE_EQ(sim.dt(), plane.dt());
  }
}

TEST(Walls, ABallAtAConvexEdgeTouchesItOnce) {
  // Faces z = 0 (x <= 0) and x = 0 (z <= 0) of one wall meet at the y axis. A ball in
  // the edge's region, at R - overlap from (0, 0, 0) along (1, 0, 1) / sqrt 2, is pushed
  // once along that direction; one in face z = 0's region only by that face.
  const double overlap = 1e-6, k = 1.6e7 * 1e7 / 2.6e7;
  const Vec3 m = Vec3(1, 0, 1).normalized();
  const std::vector<std::pair<Vec3, Vec3>> cases = {
      {(kR - overlap) * m, k * overlap * m},
      {Vec3(-0.2e-3, 0, kR - overlap), k * overlap * Vec3::UnitZ()}};
  for (const auto& [x, force] : cases) {
    Simulation<Space3D> sim(clean_params());
    sim.add_particle(x, kR);
    const int w = sim.walls().add_wall("cutter", 1e7, 1.0, 0.5);
    sim.walls().add_triangle(w, "top", Vec3(-4e-3, -4e-3, 0), Vec3(0, -4e-3, 0), Vec3(0, 4e-3, 0));
    sim.walls().add_triangle(w, "top", Vec3(-4e-3, -4e-3, 0), Vec3(0, 4e-3, 0),
                             Vec3(-4e-3, 4e-3, 0));
    sim.walls().add_triangle(w, "front", Vec3(0, -4e-3, 0), Vec3(0, -4e-3, -4e-3),
                             Vec3(0, 4e-3, 0));
    sim.step();
    EXPECT_LT((sim.particles().force[0] - force).norm(), 1e-9 * force.norm());
    EXPECT_LT((sim.walls().wall_force(w) + force).norm(), 1e-9 * force.norm());
  }
}

TEST(Walls, FrictionCarriesAcrossAFacetEdge) {
  // A ball pressed on a rectangle made of two triangles slides along x across their
  // diagonal (at step ~50): its shear spring is the wall's, not a face's, so the
  // friction grows as ks u dt s through the crossing and slips at mu Fn after step 100
  // (the numbers of FrictionalWallSlipsAtSmallerFriction).
  const double overlap = 1e-6, k = 1.6e7 * 1e7 / 2.6e7;
  const double ks = (1.6e7 / 3) * (1e7 / 2) / (1.6e7 / 3 + 1e7 / 2), mu = 0.3;
  Simulation<Space3D> sim(clean_params(0.5));
  const int w = sim.walls().add_wall("floor", 1e7, 2.0, mu);
  const int lower = sim.walls().add_triangle(w, "floor", Vec3(-4e-3, -4e-3, 0),
                                             Vec3(4e-3, -4e-3, 0), Vec3(4e-3, 4e-3, 0));
  const int upper = sim.walls().add_triangle(w, "floor", Vec3(-4e-3, -4e-3, 0), Vec3(4e-3, 4e-3, 0),
                                             Vec3(-4e-3, 4e-3, 0));
  sim.add_particle(Vec3(-1e-3, 0, kR - overlap), kR);
  sim.step();  // the time step, from the ball alone on the wall
  const double dt = sim.dt(), fn = k * overlap;
  const double speed = mu * fn / (ks * dt * 100.5);
  const Vec3 x0(-speed * dt * 50.5, 0, kR - overlap), dir = Vec3::UnitX();
  prescribe(sim, 0, x0, Vec3::Zero());
  sim.step();  // at rest: no shear yet
  bool crossed = false;
  for (int s = 1; s <= 150; ++s) {
    prescribe(sim, 0, x0 + speed * dt * s * dir, speed * dir);
    sim.step();
    const Vec3 f = sim.particles().force[0];
    ASSERT_NEAR(f.z(), fn, 1e-9 * fn) << "step " << s;
    const double expected = s <= 100 ? ks * speed * dt * s : mu * fn;
    ASSERT_NEAR(std::hypot(f.x(), f.y()), expected, 1e-9 * fn) << "step " << s;
    const auto& faces = sim.walls().faces();
    const bool on_lower = faces[static_cast<std::size_t>(lower)].force.norm() > 0.0;
    ASSERT_NE(on_lower, faces[static_cast<std::size_t>(upper)].force.norm() > 0.0) << "step " << s;
    crossed = crossed || on_lower;
  }
  EXPECT_TRUE(crossed);
}

TEST(Walls, TriangleFaceIsItsOwnSensor) {
  // Two triangles of one wall, one ball on each: each face reports its own ball's force,
  // the wall the sum.
  const double overlap = 1e-6, k = 1.6e7 * 1e7 / 2.6e7;
  Simulation<Space3D> sim(clean_params());
  sim.add_particle(Vec3(1e-3, 1e-3, kR - overlap), kR);
  sim.add_particle(Vec3(11e-3, 1e-3, kR - 2 * overlap), kR);
  const int w = sim.walls().add_wall("cutter", 1e7, 1.0, 0.5);
  const int f1 =
      sim.walls().add_triangle(w, "rake", Vec3::Zero(), Vec3(4e-3, 0, 0), Vec3(0, 4e-3, 0));
  const int f2 = sim.walls().add_triangle(w, "chamfer", Vec3(10e-3, 0, 0), Vec3(14e-3, 0, 0),
                                          Vec3(10e-3, 4e-3, 0));
  sim.step();
  const auto& faces = sim.walls().faces();
  EXPECT_NEAR(faces[static_cast<std::size_t>(f1)].force.z(), -k * overlap, 1e-9 * k * overlap);
  EXPECT_NEAR(faces[static_cast<std::size_t>(f2)].force.z(), -2 * k * overlap, 1e-9 * k * overlap);
  EXPECT_NEAR(sim.walls().wall_force(w).z(), -3 * k * overlap, 1e-9 * k * overlap);
}

TEST(Walls, WallCandidatesAreExactlyTheFacesWithinTheSkin) {
  // A closed mesh (a tetrahedron of 4 faces, 3 mm across) among balls scattered around
  // it, and one plane: the candidate list (ball, face) is every pair whose distance is
  // below R + skin, as a brute-force search over all faces finds, bounding boxes or not.
  Rng rng(7);
  SimulationParams params = clean_params();
  params.max_speed = 1e300;  // the balls overlap at random: only the lists are looked at
  Simulation<Space3D> sim(params);
  std::vector<Vec3> x;
  std::vector<double> r;
  for (int k = 0; k < 300; ++k) {
    x.emplace_back(rng.uniform(-2e-3, 5e-3), rng.uniform(-2e-3, 5e-3), rng.uniform(-2e-3, 5e-3));
    r.push_back(rng.uniform(0.1e-3, 0.3e-3));
    sim.add_particle(x.back(), r.back());
  }
  const int floor = sim.walls().add_wall("floor", 1e7, 1.0, 0.0);
  sim.walls().add_plane(floor, "floor", Vec3(0, 0, -1e-3), Vec3::UnitZ());
  const int w = sim.walls().add_wall("cutter", 1e7, 1.0, 0.5);
  const Vec3 a(0, 0, 0), b(3e-3, 0, 0), c(0, 3e-3, 0), d(0, 0, 3e-3);
  sim.walls().add_triangle(w, "f1", a, c, b);
  sim.walls().add_triangle(w, "f2", a, b, d);
  sim.walls().add_triangle(w, "f3", a, d, c);
  sim.walls().add_triangle(w, "f4", b, c, d);
  sim.step();
  const auto& id = sim.particles().id;
  std::set<std::pair<std::uint32_t, int>> found, expected;
  for (const WallContact& wc : sim.wall_contacts()) found.emplace(id[wc.particle], wc.face);
  const double skin = 0.25 * 0.1e-3;  // a quarter of the smallest radius, at least
  const double rmin = *std::min_element(r.begin(), r.end());
  const auto& faces = sim.walls().faces();
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const double dist = face_distance(faces[f], x[i]).distance;
      const double reach = r[i] + 0.25 * rmin;
      if (dist < reach && (faces[f].kind != FaceKind::Plane || dist >= -reach))
        expected.emplace(i, static_cast<int>(f));
    }
  ASSERT_GT(expected.size(), 20u);
  EXPECT_GE(0.25 * rmin, skin);
  EXPECT_EQ(found, expected);
}

// --- segments (2D) ------------------------------------------------------------------------

TEST(Walls, BallSegmentContact2D) {
  // Segment a = (-2, 0, -1) mm -> b = (2, 0, 1) mm in the x-z plane; K = 2.6667e9 N/m.
  const Vec3 a(-2e-3, 0, -1e-3), b(2e-3, 0, 1e-3);
  const Vec3 normal = Vec3(-1, 0, 2).normalized();  // left normal of a -> b
  const double overlap = 1e-7, k = 8e9 * 4e9 / 12e9;
  struct Case {
    Vec3 closest, direction;
  };
  const Case cases[] = {{Vec3::Zero(), normal},  // over the middle, either side
                        {Vec3::Zero(), -normal},
                        {Vec3(1e-3, 0, 0.5e-3), normal},      // three quarters along
                        {b, Vec3(1, 0, 0.2).normalized()},    // past the end b: from the end point
                        {a, Vec3(-1, 0, 0.5).normalized()}};  // past the end a
  for (const Case& c : cases) {
    const Vec3 x = c.closest + (kR - overlap) * c.direction;
    EXPECT_LT((closest_point_on_segment(x, a, b) - c.closest).norm(), 1e-15);
    Simulation<Plane2D> sim(clean_params());
    sim.add_particle(x, kR);
    const int w = sim.walls().add_wall("cutter", 4e9, 1.0, 0.5);
    const int f = sim.walls().add_segment(w, "face", a, b);
    EXPECT_LT((sim.walls().faces()[static_cast<std::size_t>(f)].normal - normal).norm(), 1e-15);
    sim.step();
    const Vec3 expected = k * overlap * c.direction;
    EXPECT_LT((sim.particles().force[0] - expected).norm(), 1e-9 * expected.norm())
        << c.closest.transpose() << " / " << c.direction.transpose();
    EXPECT_LT((sim.walls().wall_force(w) + expected).norm(), 1e-9 * expected.norm());
  }
}

// --- friction ---------------------------------------------------------------------------

TEST(Walls, FrictionlessWallExertsNoTangentialForce) {
  const double overlap = 1e-6, k = 1.6e7 * 1e7 / 2.6e7;
  Simulation<Space3D> sim(clean_params(/*friction=*/0.5));
  const Vec3 x0(0, 0, kR - overlap);
  sim.add_particle(x0, kR);
  const int w = sim.walls().add_wall("floor", 1e7, 1.0, /*friction=*/0.0);
  sim.walls().add_plane(w, "floor", Vec3::Zero(), Vec3::UnitZ());
  sim.step();
  const double dt = sim.dt();
  const Vec3 u(0.3, -0.2, 0.0);  // m/s, sliding
  for (int s = 1; s <= 100; ++s) {
    prescribe(sim, 0, x0 + u * dt * s, u);
    sim.step();
    const Vec3 f = sim.particles().force[0];
    ASSERT_EQ(f.x(), 0.0);
    ASSERT_EQ(f.y(), 0.0);
    ASSERT_NEAR(f.z(), k * overlap, 1e-9 * k * overlap);
    ASSERT_EQ(sim.walls().wall_force(w).x(), 0.0);
    ASSERT_EQ(sim.particles().moment[0], Vec3::Zero());
  }
}

TEST(Walls, FrictionalWallSlipsAtSmallerFriction) {
  // Ball friction 0.5, wall friction 0.3: mu = 0.3. Shear stiffness in series:
  // ks = (1.6e7 / 3) (1e7 / 2) / (1.6e7 / 3 + 1e7 / 2) = 2.5806e6 N/m (ball kn/ks 3,
  // wall kn/ks 2). Fn = 6.1538 N; |Fs| = ks u dt k until mu Fn = 1.8462 N.
  const double overlap = 1e-6, k = 1.6e7 * 1e7 / 2.6e7;
  const double ks = (1.6e7 / 3) * (1e7 / 2) / (1.6e7 / 3 + 1e7 / 2), mu = 0.3;
  Simulation<Space3D> sim(clean_params(0.5));
  const Vec3 x0(0, 0, kR - overlap);
  sim.add_particle(x0, kR);
  const int w = sim.walls().add_wall("floor", 1e7, 2.0, mu);
  sim.walls().add_plane(w, "floor", Vec3::Zero(), Vec3::UnitZ());
  sim.step();
  const double dt = sim.dt();
  const double fn = k * overlap;
  const double speed = mu * fn / (ks * dt * 100.5);
  const Vec3 dir = Vec3(0.6, 0.8, 0);
  for (int s = 1; s <= 200; ++s) {
    prescribe(sim, 0, x0 + speed * dt * s * dir, speed * dir);
    sim.step();
    const Vec3 f = sim.particles().force[0];
    ASSERT_NEAR(f.z(), fn, 1e-9 * fn);
    const Vec3 fs(f.x(), f.y(), 0);
    const double expected = s <= 100 ? ks * speed * dt * s : mu * fn;
    ASSERT_NEAR(fs.norm(), expected, 1e-9 * fn) << "step " << s;
    ASSERT_LT((fs.normalized() + dir).norm(), 1e-9);  // opposes the sliding
    // The tangential force acts at the contact point, R below the centre:
    // M = (-R z) x Fs on the ball (arm R - overlap / 2).
    const Vec3 m = Vec3(0, 0, -(kR - 0.5 * overlap)).cross(f);
    ASSERT_LT((sim.particles().moment[0] - m).norm(), 1e-9 * fn * kR);
    ASSERT_LT((sim.walls().wall_force(w) + f).norm(), 1e-12 * fn);
  }
}

TEST(Walls, MovingWallDragsTheBall) {
  // The wall slides along +x under a ball held still: the relative velocity of the ball
  // is -u, so friction on the ball points along +x (the ball is dragged along).
  const double overlap = 1e-6;
  Simulation<Space3D> sim(clean_params(0.5));
  const Vec3 x0(0, 0, kR - overlap);
  sim.add_particle(x0, kR);
  const int w = sim.walls().add_wall("belt", 1e7, 1.0, 0.5);
  sim.walls().add_plane(w, "belt", Vec3::Zero(), Vec3::UnitZ());
  sim.walls().walls()[static_cast<std::size_t>(w)].velocity = Vec3(0.1, 0, 0);
  sim.step();
  const double dt = sim.dt();
  for (int s = 0; s < 20; ++s) {
    prescribe(sim, 0, x0, Vec3::Zero());
    sim.step();
  }
  EXPECT_GT(sim.particles().force[0].x(), 0.0);
  EXPECT_NEAR(sim.walls().walls()[static_cast<std::size_t>(w)].displacement.x(), 0.1 * dt * 21,
              1e-9 * 0.1 * dt * 21);
}

}  // namespace
}  // namespace rockcut
