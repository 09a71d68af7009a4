// Confinement (brief section 5): the 3D shining lamp loads the top and lateral faces of
// a box with p x area and leaves the inside dark, follows heaps and tilted faces, and
// is shadowed by the cutter; the 2D spanning chain runs unbroken from the cutter to the
// walls with forces normal to itself and p x span in total.
#include <gtest/gtest.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/base/random.h"
#include "core/cutting/confinement.h"

namespace rockcut {
namespace {

constexpr double kR = 0.2e-3;  // ball radius, m
constexpr double kP = 10e6;    // Pa

struct Body {
  std::vector<Vec3> x;
  std::vector<double> r;
  std::vector<std::array<int, 3>> site;  // lattice indices
};

// Face-centred cubic lattice of touching balls with the cube axes along x, y, z: sites
// (i, j, k) * s with i + j + k even, s = r sqrt 2. Seen along any axis its projection is
// a square lattice of spacing s, which the discs cover, so every face is fully lit.
Body fcc_box(int ni, int nj, int nk, double r = kR) {
  Body b;
  const double s = r * std::numbers::sqrt2;
  for (int k = 0; k <= nk; ++k)
    for (int j = 0; j <= nj; ++j)
      for (int i = 0; i <= ni; ++i) {
        if ((i + j + k) % 2 != 0) continue;
        b.x.emplace_back(i * s, j * s, k * s);
        b.r.push_back(r);
        b.site.push_back({i, j, k});
      }
  return b;
}

struct Signed {
  double neg[3] = {0, 0, 0}, pos[3] = {0, 0, 0};
};
Signed signed_sums(const std::vector<Vec3>& f) {
  Signed s;
  for (const Vec3& v : f)
    for (int a = 0; a < 3; ++a) (v[a] < 0 ? s.neg[a] : s.pos[a]) += v[a];
  return s;
}

Occluder quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  Occluder o;
  o.triangles.push_back({a, b, c});
  o.triangles.push_back({a, c, d});
  return o;
}

// --- interface ------------------------------------------------------------------------

TEST(Confinement, MethodsBehindOneInterfaceGiveZeroAtZeroPressure) {
  const Body b = fcc_box(6, 4, 4);
  std::vector<std::unique_ptr<Confinement>> methods;
  methods.push_back(std::make_unique<ShiningLamp>(0.0));
  methods.push_back(std::make_unique<SpanningChain>(0.0, -kR, 6 * kR * std::numbers::sqrt2 + kR));
  EXPECT_EQ(methods[0]->name(), "shining_lamp");
  EXPECT_EQ(methods[1]->name(), "spanning_chain");
  for (auto& m : methods) {
    std::vector<Vec3> f(3, Vec3::Ones());
    m->compute(b.x, b.r, Occluder{}, f);
    ASSERT_EQ(f.size(), b.x.size());
    for (const Vec3& v : f) EXPECT_EQ(v, Vec3::Zero());
    m->compute({}, {}, Occluder{}, f);
    EXPECT_TRUE(f.empty());
  }
}

// --- shining lamp ---------------------------------------------------------------------

TEST(ShiningLamp, BoxFacesCarryPressureTimesAreaAndTheInsideIsDark) {
  const int ni = 40, nj = 20, nk = 16;  // about 7300 balls
  const Body b = fcc_box(ni, nj, nk);
  const double s = kR * std::numbers::sqrt2;
  const double lx = ni * s + 2 * kR, ly = nj * s + 2 * kR, lz = nk * s + 2 * kR;
  ShiningLamp lamp(kP);
  std::vector<Vec3> f;
  lamp.compute(b.x, b.r, Occluder{}, f);
  EXPECT_DOUBLE_EQ(lamp.last_pixel_size(), kR / 4);

  // Each lamp pushes along its own light direction only, so the signed sums split the
  // forces by face. The bottom (n_z < 0) rests on the floor and gets nothing.
  const Signed sum = signed_sums(f);
  const double top = kP * lx * ly, side_x = kP * ly * lz, side_y = kP * lx * lz;
  EXPECT_NEAR(-sum.neg[2], top, 0.03 * top);
  EXPECT_EQ(sum.pos[2], 0.0);
  EXPECT_NEAR(-sum.neg[0], side_x, 0.03 * side_x);  // on the +x face
  EXPECT_NEAR(sum.pos[0], side_x, 0.03 * side_x);   // on the -x face
  EXPECT_NEAR(-sum.neg[1], side_y, 0.03 * side_y);
  EXPECT_NEAR(sum.pos[1], side_y, 0.03 * side_y);
  EXPECT_NEAR(lamp.lit_area()[0], lx * ly, 0.03 * lx * ly);

  // The first layer under a face is seen through the gaps of the face layer; from the
  // third layer in, every ball is hidden behind the one two layers above it.
  int dark = 0, inner = 0;
  for (std::size_t q = 0; q < b.x.size(); ++q) {
    const auto [i, j, k] = b.site[q];
    const bool interior = i >= 2 && i <= ni - 2 && j >= 2 && j <= nj - 2 && k <= nk - 2;
    if (!interior) continue;
    ++inner;
    if (f[q] == Vec3::Zero()) ++dark;
  }
  EXPECT_GT(inner, 4500);
  EXPECT_EQ(dark, inner);
  // Away from the edges the top layer is pushed straight down.
  for (std::size_t q = 0; q < b.x.size(); ++q) {
    const auto [i, j, k] = b.site[q];
    if (k == nk && i >= 2 && i <= ni - 2 && j >= 2 && j <= nj - 2) {
      EXPECT_LT(f[q].z(), 0.0);
      EXPECT_EQ(f[q].x(), 0.0);
      EXPECT_EQ(f[q].y(), 0.0);
    }
  }
}

TEST(ShiningLamp, SimpleCubicInteriorBallsAreDarkAndGapsLetLightThrough) {
  // Simple cubic: balls with all 6 neighbours are hidden exactly behind a face ball;
  // the aligned gaps pass light, so a face carries only its discs, pi/4 of its area.
  const int n[3] = {20, 10, 8};
  std::vector<Vec3> x;
  std::vector<double> r;
  std::vector<std::array<int, 3>> site;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        x.emplace_back(2 * kR * i, 2 * kR * j, 2 * kR * k);
        r.push_back(kR);
        site.push_back({i, j, k});
      }
  // A pixel size incommensurate with the lattice: identical grid-aligned discs would
  // all share one pixel-sampling error (+3.4 % at r = 4 pixels).
  ShiningLamp lamp(kP, kR / 4.37);
  std::vector<Vec3> f;
  lamp.compute(x, r, Occluder{}, f);
  for (std::size_t q = 0; q < x.size(); ++q) {
    const auto [i, j, k] = site[q];
    const bool all_six = i > 0 && i < n[0] - 1 && j > 0 && j < n[1] - 1 && k > 0 && k < n[2] - 1;
    if (all_six) {
      EXPECT_EQ(f[q], Vec3::Zero()) << i << " " << j << " " << k;
    }
  }
  const double discs = n[0] * n[1] * std::numbers::pi * kR * kR;
  EXPECT_NEAR(lamp.lit_area()[0], discs, 0.01 * discs);
}

TEST(ShiningLamp, TiltedFaceReceivesPressureAlongItsNormal) {
  // An FCC block cut by a plane: the face is a staircase of balls, not aligned with
  // the lattice. A patch in its middle must carry p x patch area along -n.
  const Vec3 n =
      Vec3(std::sin(0.45) * std::cos(0.5), std::sin(0.45) * std::sin(0.5), std::cos(0.45));
  const int ni = 50, nj = 36, nk = 40;
  const double s = kR * std::numbers::sqrt2;
  const Body all = fcc_box(ni, nj, nk);
  const Vec3 top_centre(ni * s / 2, nj * s / 2, 0.6 * nk * s);
  Body b;
  for (std::size_t q = 0; q < all.x.size(); ++q) {
    if (n.dot(all.x[q] - top_centre) <= 0.0) {
      b.x.push_back(all.x[q]);
      b.r.push_back(all.r[q]);
    }
  }
  ShiningLamp lamp(kP);
  std::vector<Vec3> f;
  lamp.compute(b.x, b.r, Occluder{}, f);
  // Footprint window in x-y well inside the face, its edges half-way between lattice
  // planes so that it holds whole lattice cells; the patch area is footprint / n_z.
  const double hx = 14.5 * s, hy = 10.5 * s;
  Vec3 total = Vec3::Zero();
  for (std::size_t q = 0; q < b.x.size(); ++q) {
    const Vec3 d = b.x[q] - top_centre;
    if (std::abs(d.x()) < hx && std::abs(d.y()) < hy) total += f[q];
  }
  const double area = 4 * hx * hy / n.z();
  const Vec3 expected = -kP * area * n;
  EXPECT_LT((total - expected).norm(), 0.03 * expected.norm())
      << total.transpose() << " vs " << expected.transpose();
  EXPECT_LT(total.normalized().cross(-n).norm(), 0.02);
}

TEST(ShiningLamp, RaisedHeapIsLoadedAndShadesTheSurfaceBeneath) {
  const int ni = 40, nj = 20, nk = 8;
  Body b = fcc_box(ni, nj, nk);
  const double s = kR * std::numbers::sqrt2;
  const std::size_t box_balls = b.x.size();
  // A stepped pile on the top, continuing the lattice, in front of where a cutter
  // would stand (the cutter itself is tested below).
  const int i0 = 24, i1 = 36, j0 = 4, j1 = 16, layers = 4;
  for (int l = 1; l <= layers; ++l)
    for (int j = j0 + l; j <= j1 - l; ++j)
      for (int i = i0 + l; i <= i1 - l; ++i) {
        if ((i + j + nk + l) % 2 != 0) continue;
        b.x.emplace_back(i * s, j * s, (nk + l) * s);
        b.r.push_back(kR);
        b.site.push_back({i, j, nk + l});
      }
  ShiningLamp lamp(kP);
  std::vector<Vec3> f;
  lamp.compute(b.x, b.r, Occluder{}, f);

  const double lx = ni * s + 2 * kR, ly = nj * s + 2 * kR;
  const double top = kP * lx * ly;
  EXPECT_NEAR(-signed_sums(f).neg[2], top, 0.03 * top);  // same footprint
  double heap_down = 0.0;
  for (std::size_t q = box_balls; q < b.x.size(); ++q) heap_down -= std::min(f[q].z(), 0.0);
  // The heap now carries its footprint: at least its fully covered core, at most the
  // outline of its first layer (whose edge rows hold every other site only, so the
  // box shows between them).
  const double core = kP * ((i1 - i0 - 4) * s + 2 * kR) * ((j1 - j0 - 4) * s + 2 * kR);
  const double outline = kP * ((i1 - i0 - 2) * s + 2 * kR) * ((j1 - j0 - 2) * s + 2 * kR);
  EXPECT_GT(heap_down, core);
  EXPECT_LT(heap_down, outline);
  for (std::size_t q = box_balls; q < b.x.size(); ++q) {
    if (b.site[q][2] == nk + layers) {
      EXPECT_LT(f[q].z(), 0.0);  // the heap's top
    }
  }
  // The box's top layer under the heap is in the dark now, and lit elsewhere.
  int under = 0;
  for (std::size_t q = 0; q < box_balls; ++q) {
    const auto [i, j, k] = b.site[q];
    if (k != nk) continue;
    if (i >= i0 + 2 && i <= i1 - 2 && j >= j0 + 2 && j <= j1 - 2) {
      ++under;
      EXPECT_EQ(f[q], Vec3::Zero());
    } else if (i >= 2 && i <= ni - 2 && j >= 2 && j <= nj - 2 && (i < i0 || i > i1)) {
      EXPECT_LT(f[q].z(), 0.0);
    }
  }
  EXPECT_GT(under, 20);
  // The heap's sides are lit by the side lamps.
  double heap_side = 0.0;
  for (std::size_t q = box_balls; q < b.x.size(); ++q) heap_side += std::max(f[q].x(), 0.0);
  EXPECT_GT(heap_side, 0.5 * kP * (layers * s) * ((j1 - j0 - 2) * s));
}

TEST(ShiningLamp, OnlyTheBodyIsLoadedNotALooseGrainAboveIt) {
  // An fcc box (one fragment) and a grain hovering 2 R above the middle of its top (a
  // fragment of its own): the grain gets nothing and hides nothing, so the box gets
  // exactly what it gets alone, and the top still carries p x its area.
  const int ni = 20, nj = 20, nk = 6;
  Body b = fcc_box(ni, nj, nk);
  const double s = kR * std::numbers::sqrt2;
  std::vector<std::uint32_t> fragment(b.x.size(), 0);
  ShiningLamp lamp(kP);
  std::vector<Vec3> alone;
  confine_largest_fragment(lamp, b.x, b.r, fragment, Occluder{}, alone);
  b.x.emplace_back(0.5 * ni * s, 0.5 * nj * s, nk * s + 3 * kR);
  b.r.push_back(kR);
  fragment.push_back(static_cast<std::uint32_t>(b.x.size() - 1));
  std::vector<Vec3> f;
  confine_largest_fragment(lamp, b.x, b.r, fragment, Occluder{}, f);
  ASSERT_EQ(f.size(), b.x.size());
  EXPECT_EQ(f.back(), Vec3::Zero());
  for (std::size_t q = 0; q + 1 < f.size(); ++q) EXPECT_EQ(f[q], alone[q]) << "ball " << q;
  const double top = kP * (ni * s + 2 * kR) * (nj * s + 2 * kR);
  EXPECT_NEAR(-signed_sums(f).neg[2], top, 0.03 * top);
  // Given to the lamp as it is, the grain is lit from above and the sides and shades
  // the top beneath it: loaded downwards by about p pi R^2.
  std::vector<Vec3> raw;
  lamp.compute(b.x, b.r, Occluder{}, raw);
  EXPECT_NEAR(-raw.back().z(), kP * std::numbers::pi * kR * kR,
              0.1 * kP * std::numbers::pi * kR * kR);
}

TEST(ShiningLamp, APermeablePileIsNeitherLoadedNorShadingTheRockUnderIt) {
  // The raised heap of the test above, one fragment with the box, taken out of it as a
  // pile the mud flows through (detach_from_fragments): the heap gets nothing and the
  // box gets exactly what it gets alone, its top p x its area. A heap grain stands first,
  // so the body's label has to move to the box's first ball.
  const int ni = 30, nj = 16, nk = 6;
  const Body box = fcc_box(ni, nj, nk);
  const double s = kR * std::numbers::sqrt2;
  Body b;
  for (int l = 1; l <= 3; ++l)
    for (int j = 4 + l; j <= 12 - l; ++j)
      for (int i = 12 + l; i <= 24 - l; ++i) {
        if ((i + j + nk + l) % 2 != 0) continue;
        b.x.emplace_back(i * s, j * s, (nk + l) * s);
        b.r.push_back(kR);
      }
  const std::size_t heap = b.x.size();
  ASSERT_GT(heap, 20u);
  b.x.insert(b.x.end(), box.x.begin(), box.x.end());
  b.r.insert(b.r.end(), box.r.begin(), box.r.end());
  std::vector<std::uint32_t> fragment(b.x.size(), 0);
  std::vector<char> pile(b.x.size(), 0);
  for (std::size_t q = 0; q < b.x.size(); ++q) pile[q] = b.x[q].z() - b.r[q] > nk * s;
  EXPECT_EQ(std::count(pile.begin(), pile.end(), 1), static_cast<long>(heap));
  detach_from_fragments(fragment, pile);
  for (std::size_t q = 0; q < heap; ++q) EXPECT_EQ(fragment[q], q);
  for (std::size_t q = heap; q < b.x.size(); ++q) EXPECT_EQ(fragment[q], heap);

  ShiningLamp lamp(kP);
  std::vector<Vec3> alone, f;
  lamp.compute(box.x, box.r, Occluder{}, alone);
  confine_largest_fragment(lamp, b.x, b.r, fragment, Occluder{}, f);
  for (std::size_t q = 0; q < heap; ++q) EXPECT_EQ(f[q], Vec3::Zero()) << "heap ball " << q;
  for (std::size_t q = 0; q < box.x.size(); ++q)
    EXPECT_EQ(f[heap + q], alone[q]) << "box ball " << q;
  const double top = kP * (ni * s + 2 * kR) * (nj * s + 2 * kR);
  EXPECT_NEAR(-signed_sums(f).neg[2], top, 0.03 * top);
  EXPECT_THROW(detach_from_fragments(fragment, std::vector<char>(3, 0)), std::invalid_argument);
}

TEST(ShiningLamp, CutterTouchingAStepKeepsTheMudOffIt) {
  // A groove cut along +x up to a step; the cutter (a vertical plate, two triangles)
  // stands against the step. Without it the lamp shining along +x loads the step
  // face; with it the step is in its shadow. The plate is edge-on to the lamp above
  // and behind the rock for the lamp on +x, so those loads do not change.
  const int ni = 40, nj = 20, nk = 12, ic = 20, cut_layers = 4;
  const double s = kR * std::numbers::sqrt2;
  const Body all = fcc_box(ni, nj, nk);
  Body b;
  for (std::size_t q = 0; q < all.x.size(); ++q) {
    const auto [i, j, k] = all.site[q];
    if (i < ic && k > nk - cut_layers) continue;
    b.x.push_back(all.x[q]);
    b.r.push_back(all.r[q]);
    b.site.push_back(all.site[q]);
  }
  const double floor_top = (nk - cut_layers) * s + kR, top = nk * s + kR;
  const double xp = ic * s - kR - 0.01 * kR;
  const Occluder cutter =
      quad(Vec3(xp, -1e-3, floor_top - 0.5 * kR), Vec3(xp, 1e-2, floor_top - 0.5 * kR),
           Vec3(xp, 1e-2, top + 5e-3), Vec3(xp, -1e-3, top + 5e-3));

  auto step_push = [&](const std::vector<Vec3>& f) {
    double sum = 0.0;
    for (std::size_t q = 0; q < b.x.size(); ++q) {
      if (b.site[q][0] >= ic && b.site[q][2] > nk - cut_layers) sum += std::max(f[q].x(), 0.0);
    }
    return sum;
  };
  ShiningLamp open(kP), shaded(kP);
  std::vector<Vec3> f_open, f_shaded;
  open.compute(b.x, b.r, Occluder{}, f_open);
  shaded.compute(b.x, b.r, cutter, f_shaded);
  const double ly = nj * s + 2 * kR;
  const double step = kP * ly * (top - floor_top);
  EXPECT_NEAR(step_push(f_open), step, 0.05 * step);
  // Touching the step, the plate keeps the mud off it (but for a sliver at its lower end,
  // where the step's grains curve away from the plate by more than the contact gap).
  EXPECT_LT(step_push(f_shaded), 0.02 * step);
  EXPECT_NEAR(open.lit_area()[1] - shaded.lit_area()[1], ly * (top - floor_top),
              0.05 * ly * (top - floor_top));
  for (int lamp : {0, 2, 3, 4}) {
    EXPECT_EQ(open.lit_area()[static_cast<std::size_t>(lamp)],
              shaded.lit_area()[static_cast<std::size_t>(lamp)])
        << lamp;
  }
}

// The mud on the cutter (brief: a closed body in a uniform pressure feels no net force):
// a plate whose one side is covered by the rock and the other open to the mud is pushed
// towards the rock by p x its area, and by nothing across the cut.
TEST(ShiningLamp, MudPushesAHalfCoveredCutterTowardsTheRock) {
  const Body b = fcc_box(20, 20, 20);
  const double s = kR * std::numbers::sqrt2, side = 20 * s;
  const double y0 = 0.25 * side, y1 = 0.75 * side, z0 = 0.25 * side, z1 = 0.75 * side;
  const double area = (y1 - y0) * (z1 - z0);
  for (const double xp : {-0.5e-3, side + 0.5e-3}) {
    SCOPED_TRACE(xp);
    const Occluder plate =
        quad(Vec3(xp, y0, z0), Vec3(xp, y1, z0), Vec3(xp, y1, z1), Vec3(xp, y0, z1));
    ShiningLamp lamp(kP);
    std::vector<Vec3> f;
    lamp.compute(b.x, b.r, plate, f);
    // Lit from its open side only, and only by that side's lamp: pixel centres inside.
    const double h = lamp.last_pixel_size();
    const double expected = kP * area;
    const double sign = xp < 0 ? 1.0 : -1.0;  // towards the rock
    EXPECT_NEAR(lamp.occluder_force().x(), sign * expected, kP * 2.0 * (y1 - y0 + z1 - z0) * h);
    EXPECT_EQ(lamp.occluder_force().y(), 0.0);
    EXPECT_EQ(lamp.occluder_force().z(), 0.0);  // nothing shines from below: not represented
  }
  // A plate with nothing behind it on either side is lit by both lamps: no net force.
  const double xp = side + 0.5e-3;
  Occluder both = quad(Vec3(xp, y0, z0), Vec3(xp, y1, z0), Vec3(xp, y1, z1), Vec3(xp, y0, z1));
  Body lone;  // two balls that span the grid but cover none of the plate
  lone.x = {Vec3(xp + 3e-3, 0.0, 0.0), Vec3(xp + 3e-3, side, side)};
  lone.r = {kR, kR};
  ShiningLamp lamp(kP);
  std::vector<Vec3> f;
  lamp.compute(lone.x, lone.r, both, f);
  EXPECT_GT(lamp.occluder_lit_area()[1], 0.9 * area);
  EXPECT_EQ(lamp.occluder_lit_area()[1], lamp.occluder_lit_area()[2]);
  EXPECT_EQ(lamp.occluder_force().x(), 0.0);
}

TEST(ShiningLamp, TiltedCutterKeepsTheMudOffOnlyWhereItTouches) {
  // An inclined opaque plate rising along x over the top layer. The lamp above loads the
  // balls standing above it (per-pixel plate depth), not those the plate lies on (within
  // the contact gap, a smallest grain diameter, of their tops), and again those far enough
  // under it for mud to fill the gap (the clearance under a cutter's body).
  const int ni = 80, nj = 12, nk = 6;
  const double s = kR * std::numbers::sqrt2;
  const Body b = fcc_box(ni, nj, nk);
  const double zc = nk * s, xm = 40 * kR, slope = 0.1;
  auto plate_z = [&](double x) { return zc + slope * (x - xm); };
  const Occluder plate = quad(Vec3(-1e-3, -1e-3, plate_z(-1e-3)), Vec3(4e-2, -1e-3, plate_z(4e-2)),
                              Vec3(4e-2, 1e-2, plate_z(4e-2)), Vec3(-1e-3, 1e-2, plate_z(-1e-3)));
  ShiningLamp lamp(kP);
  std::vector<Vec3> f_open, f;
  lamp.compute(b.x, b.r, Occluder{}, f_open);
  lamp.compute(b.x, b.r, plate, f);
  int above = 0, touched = 0, wetted = 0;
  for (std::size_t q = 0; q < b.x.size(); ++q) {
    const auto [i, j, k] = b.site[q];
    if (k != nk || j < 2 || j > nj - 2) continue;
    const double x = b.x[q].x(), top = zc + kR;
    if (plate_z(x + kR) < zc - kR) {  // the whole ball stands above the plate
      ++above;
      EXPECT_EQ(f[q].z(), f_open[q].z());
    } else if (plate_z(x - kR) > top && plate_z(x + kR) < top + 0.5 * kR) {  // lying on it
      ++touched;
      EXPECT_EQ(f[q].z(), 0.0);
    } else if (plate_z(x - kR) > top + 2.5 * kR) {  // a gap wider than a grain diameter
      ++wetted;
      EXPECT_EQ(f[q].z(), f_open[q].z());
    }
  }
  EXPECT_GT(above, 20);
  EXPECT_GT(touched, 5);
  EXPECT_GT(wetted, 20);
}

TEST(ShiningLamp, SameForcesOnAnyThreadCount) {
  Rng rng(7);
  Body b = fcc_box(30, 16, 12);
  for (std::size_t q = 0; q < b.x.size(); ++q) {
    b.x[q] += 0.3 * kR * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    b.r[q] = kR * rng.uniform(0.7, 1.1);
  }
  const Occluder cutter = quad(Vec3(5e-3, -1e-3, 2e-3), Vec3(5e-3, 1e-2, 2e-3),
                               Vec3(6e-3, 1e-2, 8e-3), Vec3(6e-3, -1e-3, 8e-3));
  std::vector<Vec3> f1, f4;
  tbb::task_arena one(1), four(4);
  one.execute([&] { ShiningLamp(kP).compute(b.x, b.r, cutter, f1); });
  four.execute([&] { ShiningLamp(kP).compute(b.x, b.r, cutter, f4); });
  ASSERT_EQ(f1.size(), f4.size());
  for (std::size_t q = 0; q < f1.size(); ++q) ASSERT_EQ(f1[q], f4[q]) << q;
}

TEST(ShiningLamp, ThirtyThousandRandomBallsTiming) {
  // A jittered, polydisperse packing (radius ratio 1.66) of about 30k balls: records
  // the time per evaluation (one thread and all) and checks the footprint is covered.
  Rng rng(11);
  const double rmax = 0.25e-3, s = rmax * std::numbers::sqrt2;
  Body b = fcc_box(56, 28, 38, rmax);
  for (std::size_t q = 0; q < b.x.size(); ++q) {
    b.x[q] += 0.25 * rmax * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    b.r[q] = rmax * rng.uniform(0.6, 1.0);
  }
  ASSERT_GT(b.x.size(), 29000u);
  ShiningLamp lamp(kP);
  std::vector<Vec3> f;
  auto time_ms = [&](int threads) {
    tbb::task_arena arena(threads);
    double best = 1e300;
    for (int rep = 0; rep < 3; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      arena.execute([&] { lamp.compute(b.x, b.r, Occluder{}, f); });
      const auto t1 = std::chrono::steady_clock::now();
      best = std::min(best, std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    return best;
  };
  const double t1 = time_ms(1), tn = time_ms(tbb::this_task_arena::max_concurrency());
  RecordProperty("balls", static_cast<int>(b.x.size()));
  RecordProperty("ms_one_thread", std::to_string(t1));
  RecordProperty("ms_all_threads", std::to_string(tn));
  std::printf("shining lamp, %zu balls: %.1f ms on 1 thread, %.1f ms on %d\n", b.x.size(), t1, tn,
              tbb::this_task_arena::max_concurrency());
  // The jittered edges are ragged: compare with the bounds of the mean edge positions.
  const double foot = (56 * s + 2 * 0.8 * rmax) * (28 * s + 2 * 0.8 * rmax);
  EXPECT_NEAR(lamp.lit_area()[0], foot, 0.05 * foot);
}

// --- spanning chain -------------------------------------------------------------------

struct Disks {
  std::vector<Vec3> x;
  std::vector<double> r;
};

// Hexagonal packing of touching disks in the x-z plane, rows along x, bottom row at z=0.
Disks hex_block(int columns, int rows, double r = kR) {
  Disks d;
  for (int k = 0; k < rows; ++k)
    for (int i = 0; i < columns - (k % 2); ++i) {
      d.x.emplace_back(r + 2 * r * i + (k % 2) * r, 0.0, k * std::sqrt(3.0) * r);
      d.r.push_back(r);
    }
  return d;
}

// Consecutive chain particles are neighbours: no gap wider than two diameters.
void expect_continuous(const SpanningChain& chain, const Disks& d) {
  for (const auto& [i, j] : chain.last_chain()) {
    EXPECT_LT((d.x[i] - d.x[j]).norm(), 4.0 * d.r[i] + 1e-12) << i << " " << j;
  }
  for (const auto& pc : chain.last_pieces()) {
    ASSERT_FALSE(pc.particles.empty());
    EXPECT_LT(d.x[pc.particles.front()].x() - pc.x_begin, 4.0 * kR);
    EXPECT_LT(pc.x_end - d.x[pc.particles.back()].x(), 4.0 * kR);
  }
}

// Total force per piece: p t (z_b - z_a, 0, -(x_b - x_a)), the pressure integrated
// along a membrane normal to itself.
void expect_normal_totals(const SpanningChain& chain, const Disks& d, const std::vector<Vec3>& f) {
  for (const auto& pc : chain.last_pieces()) {
    Vec3 total = Vec3::Zero();
    for (const std::uint32_t q : pc.particles) total += f[q];
    const double dz = d.x[pc.particles.back()].z() - d.x[pc.particles.front()].z();
    const Vec3 expected = kP * Vec3(dz, 0.0, -(pc.x_end - pc.x_begin));
    EXPECT_LT((total - expected).norm(), 1e-9 * expected.norm());
  }
}

TEST(SpanningChain, FlatTopCarriesPressureTimesWidth) {
  const Disks d = hex_block(25, 9);
  const double xr = 50 * kR;
  SpanningChain chain(kP, 0.0, xr);
  std::vector<Vec3> f;
  chain.compute(d.x, d.r, Occluder{}, f);
  ASSERT_EQ(chain.last_pieces().size(), 1u);
  EXPECT_EQ(chain.last_pieces()[0].particles.size(), 25u);  // the top row only
  expect_continuous(chain, d);
  expect_normal_totals(chain, d, f);
  Vec3 total = Vec3::Zero();
  for (std::size_t q = 0; q < d.x.size(); ++q) {
    total += f[q];
    if (d.x[q].z() < d.x.back().z() - 1e-9) {
      EXPECT_EQ(f[q], Vec3::Zero());
    } else {
      EXPECT_NEAR(f[q].x(), 0.0, 1e-9 * kP * kR);  // normal to the flat chain
    }
  }
  EXPECT_NEAR(total.z(), -kP * xr * 1.0, 1e-9 * kP * xr);
}

TEST(SpanningChain, SlopeGetsPressureAlongItsNormal) {
  // Disks above a line rising at beta removed: a staircase slope. A window in its
  // middle carries p t L along the inward normal (sin beta, 0, -cos beta).
  const double beta = 0.35, r = 0.1e-3;
  const Disks all = hex_block(240, 110, r);
  Disks d;
  for (std::size_t q = 0; q < all.x.size(); ++q) {
    if (all.x[q].z() <= 2e-3 + std::tan(beta) * all.x[q].x()) {
      d.x.push_back(all.x[q]);
      d.r.push_back(all.r[q]);
    }
  }
  const double xr = 480 * r;
  SpanningChain chain(kP, 0.0, xr);
  std::vector<Vec3> f;
  chain.compute(d.x, d.r, Occluder{}, f);
  ASSERT_EQ(chain.last_pieces().size(), 1u);
  expect_continuous(chain, d);
  expect_normal_totals(chain, d, f);
  // Window edges half-way between disk columns.
  const double x0 = 120.5 * r, x1 = 360.5 * r;
  Vec3 total = Vec3::Zero();
  for (std::size_t q = 0; q < d.x.size(); ++q) {
    if (d.x[q].x() > x0 && d.x[q].x() < x1) total += f[q];
  }
  const Vec3 expected = kP * (x1 - x0) / std::cos(beta) * Vec3(std::sin(beta), 0, -std::cos(beta));
  EXPECT_LT((total - expected).norm(), 0.03 * expected.norm())
      << total.transpose() << " vs " << expected.transpose();
  // Each interior node is pushed normal to the chord between its chain neighbours.
  const auto& pts = chain.last_pieces()[0].particles;
  for (std::size_t k = 1; k + 1 < pts.size(); ++k) {
    const Vec3 chord = d.x[pts[k + 1]] - d.x[pts[k - 1]];
    EXPECT_NEAR(f[pts[k]].dot(chord), 0.0, 1e-9 * f[pts[k]].norm() * chord.norm());
    EXPECT_NEAR(f[pts[k]].norm(), 0.5 * kP * chord.norm(), 1e-9 * kP * chord.norm());
  }
}

TEST(SpanningChain, RunsFromTheCutterToTheWallsAroundItsShadow) {
  // Sharp 2D cutter (two perpendicular 13 mm segments), back rake 15 deg, tip 1 mm
  // below the surface; the groove behind it is cut. Its shadow from above spans from
  // the back's end to the face's top, and splits the chain in two.
  const double rake = 15.0 * std::numbers::pi / 180.0, len = 13e-3;
  const Disks all = hex_block(75, 16);  // 30 mm x 5.3 mm
  const double xl = 0.0, xr = 150 * kR, surface = all.x.back().z() + kR;
  const Vec3 tip(18e-3, 0.0, surface - 1e-3);
  const Vec3 face_top = tip + len * Vec3(std::sin(rake), 0, std::cos(rake));
  const Vec3 back_end = tip + len * Vec3(-std::cos(rake), 0, std::sin(rake));
  Occluder cutter;
  cutter.segments.push_back({tip, face_top});
  cutter.segments.push_back({tip, back_end});
  auto seg_dist = [](const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (p - a - t * ab).norm();
  };
  Disks d;
  for (std::size_t q = 0; q < all.x.size(); ++q) {
    const Vec3& p = all.x[q];
    const double face_x = tip.x() + (p.z() - tip.z()) * std::tan(rake);
    if (p.z() > tip.z() && p.x() < face_x + kR) continue;  // the groove
    if (seg_dist(p, tip, face_top) < kR || seg_dist(p, tip, back_end) < kR) continue;
    d.x.push_back(p);
    d.r.push_back(kR);
  }
  SpanningChain chain(kP, xl, xr);
  std::vector<Vec3> f;
  chain.compute(d.x, d.r, cutter, f);
  const auto& pieces = chain.last_pieces();
  ASSERT_EQ(pieces.size(), 2u);
  const double s = SpanningChain::kDefaultSampleFraction * kR;
  EXPECT_EQ(pieces[0].x_begin, xl);
  EXPECT_EQ(pieces[1].x_end, xr);
  // The cutter keeps the mud off only where it lies on the rock, within a grain diameter
  // (2 r) of it: around the tip. Under the back (its clearance) and under the raked face
  // the gap is wider and the chain runs on: the shadow is far shorter than the cutter.
  EXPECT_GT(pieces[0].x_end, back_end.x() + 5e-3);
  EXPECT_LT(pieces[1].x_begin, face_top.x() - 1e-3);
  EXPECT_LT(pieces[0].x_end, tip.x() + s);
  EXPECT_GT(pieces[1].x_begin, tip.x() - s);
  const double shadow = pieces[1].x_begin - pieces[0].x_end;
  EXPECT_NEAR(chain.last_shadow_length(), shadow, 2 * s);
  // Where the chain runs under the cutter, the cutter is more than the gap above it.
  auto cutter_z = [&](double x) {
    if (x >= tip.x()) return tip.z() + (x - tip.x()) / std::tan(rake);
    return tip.z() + (tip.x() - x) * std::tan(rake);
  };
  for (const auto& pc : pieces) {
    for (const std::uint32_t q : pc.particles) {
      if (d.x[q].x() > back_end.x() && d.x[q].x() < face_top.x()) {
        EXPECT_GT(cutter_z(d.x[q].x()) - (d.x[q].z() + kR), 0.0) << d.x[q].x();
      }
    }
  }
  expect_continuous(chain, d);
  expect_normal_totals(chain, d, f);
  double down = 0.0;
  for (const Vec3& v : f) down -= v.z();
  const double expected = kP * (xr - xl - chain.last_shadow_length()) * 1.0;
  EXPECT_NEAR(down, expected, 0.01 * expected);
  // The mud meets the cutter's front at the first node after the shadow and its back at
  // the last node before it: it pushes the cutter along x by p t (z_front - z_back).
  const double z_front = d.x[pieces[1].particles.front()].z(),
               z_back = d.x[pieces[0].particles.back()].z();
  EXPECT_DOUBLE_EQ(chain.occluder_force().x(), kP * (z_front - z_back));
  EXPECT_EQ(chain.occluder_force().z(), 0.0);
}

TEST(SpanningChain, FollowsAHeapAndUnloadsTheSurfaceBeneath) {
  Disks d = hex_block(50, 8);
  const double top_z = d.x.back().z(), h = std::sqrt(3.0) * kR;
  const std::size_t block = d.x.size();
  for (int l = 1; l <= 4; ++l)  // a triangular pile on the top row
    for (int i = 20 + l; i <= 30 - l; ++i) {
      d.x.emplace_back(kR + 2 * kR * i + ((7 + l) % 2) * kR, 0.0, top_z + l * h);
      d.r.push_back(kR);
    }
  SpanningChain chain(kP, 0.0, 100 * kR);
  std::vector<Vec3> f;
  chain.compute(d.x, d.r, Occluder{}, f);
  ASSERT_EQ(chain.last_pieces().size(), 1u);
  expect_continuous(chain, d);
  // The pile's top is in the chain; the top row under the pile is not loaded.
  EXPECT_LT(f.back().z(), 0.0);
  for (std::size_t q = 0; q < block; ++q) {
    const double xq = d.x[q].x();
    if (d.x[q].z() > top_z - 1e-9 && xq > kR * (2 * 23 + 1) && xq < kR * (2 * 28 + 1)) {
      EXPECT_EQ(f[q], Vec3::Zero()) << xq;
    }
  }
  double down = 0.0;
  for (const Vec3& v : f) down -= v.z();
  EXPECT_NEAR(down, kP * 100 * kR, 1e-9 * kP * 100 * kR);
}

}  // namespace
}  // namespace rockcut
