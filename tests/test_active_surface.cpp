// Active surface (brief section 5): the study's closed forms and chamfer bookkeeping
// (shared/reference/mean_doc_active_surface.csv, active_surface_split.csv), the exact
// geometric projection of placed cutters, and second passes in carved grooves.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "core/cutting/active_surface.h"
#include "core/cutting/cutter.h"

namespace rockcut {
namespace {

constexpr double kMm = 1e-3, kMm2 = 1e-6;
constexpr double kZs = 8e-3;  // rock top

double rad(double deg) { return deg * std::numbers::pi / 180.0; }

CutterParams circular(const std::string& edge = "sharp", double chamfer_mm = 0.5) {
  CutterParams p;
  p.edge = edge;
  p.chamfer_length = chamfer_mm * kMm;
  return p;
}

CutterParams rectangular(const std::string& edge = "sharp") {
  CutterParams p;
  p.shape = "rectangular";
  p.edge = edge;
  p.thickness = 10e-3;
  return p;
}

double ac(const CutterParams& p, double doc, double y = 0.0,
          const RockProfile& rock = RockProfile::flat(kZs)) {
  return active_surface(place_cutter(p, doc, 0.0, y, kZs), rock).total;
}

TEST(ActiveSurfaceClosedForm, CircularMatchesStudy) {
  // mean_doc_active_surface.csv; 18.14 at 2.5 mm (reference README note).
  const double doc[] = {0.5, 1.0, 1.5, 2.0, 2.5};
  const double expected[] = {1.71, 4.77, 8.66, 13.15, 18.14};
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(ac_circular(13 * kMm, doc[i] * kMm, 15, 0) / kMm2, expected[i], 0.006) << doc[i];
  EXPECT_NEAR(ac_circular(13 * kMm, 1 * kMm, 15, 20), 4.77 * kMm2 * std::cos(rad(20)),
              0.006 * kMm2);
}

TEST(ActiveSurfaceClosedForm, RectangularAndSegment) {
  EXPECT_NEAR(ac_rectangular(10 * kMm, 1 * kMm, 0) / kMm2, 10.0, 1e-12);
  EXPECT_NEAR(ac_rectangular(10 * kMm, 1 * kMm, 20) / kMm2, 10.0 * std::cos(rad(20)), 1e-12);
  const double r = 2.0;
  EXPECT_NEAR(circular_segment_area(r, r), 0.5 * std::numbers::pi * r * r, 1e-12);
  EXPECT_NEAR(circular_segment_area(r, 2 * r), std::numbers::pi * r * r, 1e-12);
  EXPECT_EQ(circular_segment_area(r, 0.0), 0.0);
  EXPECT_NEAR(circular_segment_area(r, 5 * r), std::numbers::pi * r * r, 1e-12);  // clamped
}

TEST(ActiveSurfaceBookkeeping, ReproducesStudySplit) {
  // active_surface_split.csv: circular 13 mm, back rake 15 deg; % on face / chamfer.
  struct Row {
    double doc, l, face, chamfer;
  };
  const Row rows[] = {{0.5, 0.25, 37, 63}, {0.5, 0.5, 1, 99},  {1, 0.25, 65, 35}, {1, 0.5, 36, 64},
                      {1.5, 0.25, 76, 24}, {1.5, 0.5, 54, 46}, {2, 0.25, 81, 19}, {2, 0.5, 64, 36}};
  for (const Row& r : rows) {
    const AcSplit s = ac_split_bookkeeping(13 * kMm, r.doc * kMm, r.l * kMm, 15, 0);
    const double total = s.face + s.chamfer;
    EXPECT_NEAR(total, ac_circular(13 * kMm, r.doc * kMm, 15, 0), 1e-15);
    EXPECT_NEAR(100 * s.face / total, r.face, 1.0) << r.doc << " " << r.l;
    EXPECT_NEAR(100 * s.chamfer / total, r.chamfer, 1.0) << r.doc << " " << r.l;
  }
}

TEST(ActiveSurfaceGeometric, CircularMatchesClosedForm) {
  const CutterParams p = circular();
  for (double d : {0.5, 1.0, 1.5, 2.0, 2.5}) {
    const double closed = ac_circular(13 * kMm, d * kMm, 15, 0);
    const ActiveSurface a =
        active_surface(place_cutter(p, d * kMm, 0, 0, kZs), RockProfile::flat(kZs));
    EXPECT_NEAR(a.total, closed, 0.02 * closed) << d;
    // The sharp cutter's body is hidden behind its face.
    EXPECT_NEAR(a.per_face.at("face"), a.total, 1e-12 * a.total);
    EXPECT_EQ(a.per_face.at("body"), 0.0);
    EXPECT_EQ(a.per_face.at("back"), 0.0);
  }
  // Side rake: the rounded edge keeps the body's flank above the rock at these depths,
  // so the projection stays the closed form's Cs cos wc cos ws.
  CutterParams raked = p;
  raked.side_rake_deg = 20;
  const double closed_raked = ac_circular(13 * kMm, 1 * kMm, 15, 20);
  EXPECT_NEAR(ac(raked, 1 * kMm), closed_raked, 0.005 * closed_raked);
  // 96 facets: the inscribed polygon loses less than 0.5 % at 1 mm; the projection
  // itself is exact, so finer facets converge on the closed form.
  const double closed = ac_circular(13 * kMm, 1 * kMm, 15, 0);
  EXPECT_NEAR(ac(p, 1 * kMm), closed, 0.005 * closed);
  CutterParams fine = p;
  fine.segments = 960;
  EXPECT_NEAR(ac(fine, 1 * kMm), closed, 0.0001 * closed);
}

TEST(ActiveSurfaceGeometric, RectangularIsExact) {
  for (double wc : {0.0, 15.0, 30.0})
    for (const std::string edge : {"sharp", "chamfered", "blunt"}) {
      CutterParams p = rectangular(edge);
      p.back_rake_deg = wc;
      p.wearflat_length = 1 * kMm;
      EXPECT_NEAR(ac(p, 1 * kMm), 10 * kMm2, 1e-9 * kMm2) << edge << " " << wc;
    }
  // Chamfer 0.5 mm at 45 deg, back rake 15: it spans L (cos wc - sin wc tan wch) in z.
  const ActiveSurface a = active_surface(place_cutter(rectangular("chamfered"), 1 * kMm, 0, 0, kZs),
                                         RockProfile::flat(kZs));
  const double span = 0.5 * kMm * (std::cos(rad(15)) - std::sin(rad(15)));
  EXPECT_NEAR(a.per_face.at("chamfer"), 10 * kMm * span, 1e-9 * kMm2);
  EXPECT_NEAR(a.per_face.at("face"), 10 * kMm * (1 * kMm - span), 1e-9 * kMm2);
  // A wear flat is horizontal: it projects to nothing.
  CutterParams b = rectangular("blunt");
  b.wearflat_length = 1 * kMm;
  const ActiveSurface ab =
      active_surface(place_cutter(b, 1 * kMm, 0, 0, kZs), RockProfile::flat(kZs));
  EXPECT_NEAR(ab.per_face.at("face"), 10 * kMm2, 1e-9 * kMm2);
  EXPECT_EQ(ab.per_face.at("flat"), 0.0);
}

// With side rake the projection also takes the flank of the body trailing the leading
// corner: W d cos ws + d^2 sin ws / (2 sin wc cos wc) beyond the closed form W d cos ws.
TEST(ActiveSurfaceGeometric, SideRakeAddsTheLeadingFlank) {
  const double d = 1 * kMm, wc = rad(15), ws = rad(20);
  CutterParams p = rectangular();
  p.side_rake_deg = 20;
  const double closed = ac_rectangular(10 * kMm, d, 20);
  const double flank = d * d * std::sin(ws) / (2 * std::sin(wc) * std::cos(wc));
  EXPECT_NEAR(ac(p, d), closed + flank, 1e-9 * kMm2);
}

TEST(ActiveSurfaceGeometric, MeanDocAcrossTheGroove) {
  // mean_doc_active_surface.csv: circular 0.34/0.68/1.03/1.38, rectangular = doc.
  const double doc[] = {0.5, 1.0, 1.5, 2.0};
  const double mean[] = {0.34, 0.68, 1.03, 1.38};
  for (int i = 0; i < 4; ++i) {
    const CutterGeometry g = place_cutter(circular(), doc[i] * kMm, 0, 0, kZs);
    EXPECT_NEAR(mean_doc(g, RockProfile::flat(kZs)) / kMm, mean[i], 0.01) << doc[i];
    const CutterGeometry r = place_cutter(rectangular(), doc[i] * kMm, 0, 0, kZs);
    EXPECT_NEAR(mean_doc(r, RockProfile::flat(kZs)) / kMm, doc[i], 1e-9);
    EXPECT_NEAR(groove_width(r, RockProfile::flat(kZs)), 10 * kMm, 1e-12);
  }
  // The circular groove is the chord of the projected (elliptic) rim at the surface.
  const double h = 1 * kMm / std::cos(rad(15)), r = 6.5 * kMm;
  const double chord = 2 * std::sqrt(r * r - (r - h) * (r - h));
  EXPECT_NEAR(groove_width(place_cutter(circular(), 1 * kMm, 0, 0, kZs), RockProfile::flat(kZs)),
              chord, 0.002 * chord);
}

// The exact projection of a 45 deg bevel whose lowest point sits at the depth of cut:
// about 51/49 % (L = 0.25 mm) and 15/85 % (L = 0.5 mm) at 0.5 mm, back rake 15 (brief).
TEST(ActiveSurfaceGeometric, ExactBevelSplit) {
  const double d = 0.5 * kMm;
  const double nominal = ac_circular(13 * kMm, d, 15, 0);
  for (const auto& [l, face_pct] : {std::pair{0.25, 51.0}, std::pair{0.5, 15.0}}) {
    const ActiveSurface a = active_surface(place_cutter(circular("chamfered", l), d, 0, 0, kZs),
                                           RockProfile::flat(kZs));
    // The chamfer's outer rim is the sharp cutter's rim set back: same total.
    EXPECT_NEAR(a.total, nominal, 0.01 * nominal);
    EXPECT_NEAR(100 * a.per_face.at("face") / a.total, face_pct, 2.0) << l;
    EXPECT_NEAR(100 * a.per_face.at("chamfer") / a.total, 100 - face_pct, 2.0) << l;
    EXPECT_EQ(a.per_face.at("body"), 0.0);
    // The study's flat bookkeeping gives a different split (37/63 and 1/99).
    const AcSplit s = ac_split_bookkeeping(13 * kMm, d, l * kMm, 15, 0);
    EXPECT_LT(s.face, a.per_face.at("face"));
  }
}

TEST(ActiveSurfaceGeometric, TwoDimensionalCutters) {
  CutterParams p;
  p.shape = "polyline2d";
  const double d = 1 * kMm;
  const CutterGeometry g = place_cutter(p, d, 0, 0, kZs);
  const ActiveSurface a = active_surface(g, RockProfile::flat(kZs));
  EXPECT_NEAR(a.total, d * 1.0, 1e-15);  // per metre of thickness
  EXPECT_NEAR(mean_doc(g, RockProfile::flat(kZs)), d, 1e-15);
  p.edge = "chamfered";
  const ActiveSurface c = active_surface(place_cutter(p, d, 0, 0, kZs), RockProfile::flat(kZs));
  const double span = 0.5 * kMm * (std::cos(rad(15)) - std::sin(rad(15)));
  EXPECT_NEAR(c.per_face.at("chamfer"), span, 1e-15);
  EXPECT_NEAR(c.per_face.at("face"), d - span, 1e-15);
  p.edge = "blunt";
  p.wearflat_length = 1.5 * kMm;
  const ActiveSurface b = active_surface(place_cutter(p, d, 0, 0, kZs), RockProfile::flat(kZs));
  EXPECT_NEAR(b.per_face.at("face"), d, 1e-15);
  EXPECT_EQ(b.per_face.at("flat"), 0.0);
}

TEST(ActiveSurfaceProfile, FlatAndCarvedHeights) {
  const RockProfile flat = RockProfile::flat(kZs);
  EXPECT_EQ(flat.height_at(-1.0), kZs);
  EXPECT_EQ(flat.height_at(0.0), kZs);
  EXPECT_EQ(flat.height_at(1e9), kZs);
  // A rectangular pass leaves a flat-bottomed groove with vertical walls.
  const RockProfile g = RockProfile::with_groove(kZs, rectangular(), 1 * kMm, 2 * kMm);
  EXPECT_NEAR(g.height_at(2 * kMm), kZs - 1 * kMm, 1e-15);
  EXPECT_NEAR(g.height_at(-2.9 * kMm), kZs - 1 * kMm, 1e-15);
  EXPECT_NEAR(g.height_at(-3.1 * kMm), kZs, 1e-15);
  EXPECT_NEAR(g.height_left(-3 * kMm), kZs, 1e-15);
  EXPECT_NEAR(g.height_at(-3 * kMm), kZs - 1 * kMm, 1e-15);
  EXPECT_NEAR(g.height_at(6.9 * kMm), kZs - 1 * kMm, 1e-15);
  EXPECT_NEAR(g.height_at(7.1 * kMm), kZs, 1e-15);
  // A circular pass: deepest under the centre, back to the surface at the chord ends.
  const RockProfile c = RockProfile::with_groove(kZs, circular(), 1 * kMm, 0.0);
  EXPECT_NEAR(c.height_at(0.0), kZs - 1 * kMm, 1e-15);
  EXPECT_NEAR(c.height_at(3.6 * kMm), kZs, 1e-15);
  EXPECT_LT(c.height_at(3.4 * kMm), kZs);
  EXPECT_THROW(active_surface(place_cutter(circular(), 1 * kMm, 0, 0, kZs),
                              RockProfile{{1.0, 0.0}, {0.0, 0.0}}),
               std::invalid_argument);
}

TEST(ActiveSurfaceGrooves, SecondPassInTheSameGroove) {
  for (const CutterParams& p : {circular(), rectangular(), circular("chamfered", 0.25)}) {
    SCOPED_TRACE(p.shape + " " + p.edge);
    const double first1 = ac(p, 1 * kMm), first2 = ac(p, 2 * kMm);
    const RockProfile groove = RockProfile::with_groove(kZs, p, 1 * kMm, 0.0);
    // Same path, same depth: nothing left to cut.
    EXPECT_NEAR(ac(p, 1 * kMm, 0.0, groove), 0.0, 1e-9 * first1);
    // Deeper: only the band between the two outlines (they are the same shape shifted).
    const double second = ac(p, 2 * kMm, 0.0, groove);
    EXPECT_GT(second, 0.0);
    EXPECT_LT(second, first2);
    EXPECT_NEAR(second, first2 - first1, 1e-3 * first2);
  }
}

TEST(ActiveSurfaceGrooves, LateralOffsetGivesIntermediateAc) {
  for (const CutterParams& p : {circular(), rectangular()}) {
    SCOPED_TRACE(p.shape);
    const double d = 1 * kMm;
    const CutterGeometry first = place_cutter(p, d, 0, 0, kZs);
    const double a1 = active_surface(first, RockProfile::flat(kZs)).total;
    const double width = groove_width(first, RockProfile::flat(kZs));
    const RockProfile rock = RockProfile::flat(kZs).carved_by(first);
    double previous = 2 * a1;
    for (double overlap : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      const double a2 = ac(p, d, (1 - overlap) * width, rock);
      if (overlap == 0.0) {
        EXPECT_NEAR(a2, a1, 1e-9 * a1);
      }
      if (overlap == 1.0) {
        EXPECT_NEAR(a2, 0.0, 1e-9 * a1);
      }
      if (overlap > 0.0 && overlap < 1.0) {
        EXPECT_GT(a2, 0.0) << overlap;
        EXPECT_LT(a2, a1) << overlap;
      }
      EXPECT_LT(a2, previous) << overlap;
      previous = a2;
    }
    // Rectangular: the uncut strip is a (1 - overlap) share of the groove.
    if (p.shape == "rectangular") {
      EXPECT_NEAR(ac(p, d, 0.5 * width, rock), 0.5 * a1, 1e-9 * a1);
    }
  }
}

}  // namespace
}  // namespace rockcut
