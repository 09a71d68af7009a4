// Study files: schema validation with positions, expansion (full factorial, zip,
// exclude, extra points, replicates, named cutters), job identity.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "campaign/job.h"
#include "campaign/study.h"
#include "core/cutting/cutting.h"
#include "core/rock/specimen_generation.h"

namespace rockcut {
namespace {

const char* kStudy = R"(study: s
kind: cut
defaults:
  dim: 2d
  fidelity: test
  cut_length_mm: 4
cutters:
  sharp: {cutter: polyline2d, edge: sharp}
  worn: {cutter: polyline2d, edge: blunt, wearflat_mm: 1.0}
factors:
  confinement_mpa: [0, 10, 20]
  doc_mm: [0.5, 1.0]
  cutter: [sharp, worn]
)";

Study parse(const std::string& text) { return parse_study(text, "s.yaml"); }

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(StudyExpansion, FullFactorialInFileOrderFirstFactorSlowest) {
  const Study s = parse(kStudy);
  ASSERT_EQ(s.jobs.size(), 3u * 2u * 2u);
  EXPECT_EQ(s.factor_names, (std::vector<std::string>{"confinement_mpa", "doc_mm", "cutter"}));
  EXPECT_EQ(s.jobs[0].label(), "confinement_mpa=0, doc_mm=0.5, cutter=sharp");
  EXPECT_EQ(s.jobs[1].label(), "confinement_mpa=0, doc_mm=0.5, cutter=worn");
  EXPECT_EQ(s.jobs[2].label(), "confinement_mpa=0, doc_mm=1.0, cutter=sharp");
  EXPECT_EQ(s.jobs[11].label(), "confinement_mpa=20, doc_mm=1.0, cutter=worn");
  std::set<std::string> ids;
  for (const auto& j : s.jobs) ids.insert(j.id);
  EXPECT_EQ(ids.size(), s.jobs.size());
  // Named cutters are resolved into the job's parameters, and named.
  const Params& worn = s.jobs[1].params;
  EXPECT_EQ(worn["cutter"], "polyline2d");
  EXPECT_EQ(worn["cutter_name"], "worn");
  EXPECT_EQ(worn["edge"], "blunt");
  EXPECT_DOUBLE_EQ(worn["wearflat_mm"].get<double>(), 1.0);
  EXPECT_TRUE(s.jobs[0].params["wearflat_mm"].is_null());
  EXPECT_DOUBLE_EQ(s.jobs[11].params["confinement_mpa"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(s.jobs[11].params["cut_length_mm"].get<double>(), 4.0);
}

TEST(StudyExpansion, ZipOfUnequalListsIsRefusedWithPosition) {
  const std::string e = error_of(std::string(kStudy) + "zip:\n  - [confinement_mpa, doc_mm]\n");
  EXPECT_NE(e.find("s.yaml:15:23: zip[0][1]"), std::string::npos) << e;
  EXPECT_NE(e.find("one length"), std::string::npos) << e;
}

TEST(StudyExpansion, ZipCountsAndPairs) {
  const std::string text = replaced(kStudy, "doc_mm: [0.5, 1.0]", "doc_mm: [0.5, 1.0, 1.5]") +
                           "zip:\n  - [confinement_mpa, doc_mm]\n";
  const Study s = parse(text);
  ASSERT_EQ(s.jobs.size(), 3u * 2u);
  EXPECT_EQ(s.jobs[0].label(), "confinement_mpa=0, doc_mm=0.5, cutter=sharp");
  EXPECT_EQ(s.jobs[2].label(), "confinement_mpa=10, doc_mm=1.0, cutter=sharp");
  EXPECT_EQ(s.jobs[5].label(), "confinement_mpa=20, doc_mm=1.5, cutter=worn");
}

// --set on a factor gives it the levels named (a value or a list): the same jobs as the
// whole study's at those levels; a zipped factor is refused, naming the key.
TEST(StudyExpansion, TheCommandLineNarrowsAFactorToTheLevelsItNames) {
  const Study whole = parse(kStudy);
  std::set<std::string> ids;
  for (const JobSpec& j : whole.jobs) ids.insert(j.id);
  const Study one = parse_study(kStudy, "s.yaml", "", {"confinement_mpa=20"});
  ASSERT_EQ(one.jobs.size(), 4u);
  for (const JobSpec& j : one.jobs) {
    EXPECT_TRUE(ids.count(j.id)) << j.label();
    EXPECT_EQ(j.params.at("confinement_mpa"), 20.0);
  }
  EXPECT_EQ(parse_study(kStudy, "s.yaml", "", {"confinement_mpa=[0, 20]"}).jobs.size(), 8u);
  // A level the study did not have is a level like the others.
  EXPECT_EQ(parse_study(kStudy, "s.yaml", "", {"doc_mm=2"}).jobs[0].params.at("doc_mm"), 2.0);
  const std::string zipped = replaced(kStudy, "doc_mm: [0.5, 1.0]", "doc_mm: [0.5, 1.0, 1.5]") +
                             "zip:\n  - [confinement_mpa, doc_mm]\n";
  try {
    parse_study(zipped, "s.yaml", "", {"doc_mm=1.0"});
    ADD_FAILURE() << "a zipped factor was narrowed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'doc_mm' is zipped"), std::string::npos) << e.what();
  }
}

TEST(StudyExpansion, ExcludeRulesDropMatchingPoints) {
  const Study one = parse(std::string(kStudy) + "exclude:\n  - {cutter: worn, doc_mm: 0.5}\n");
  EXPECT_EQ(one.jobs.size(), 12u - 3u);
  for (const auto& j : one.jobs)
    EXPECT_FALSE(j.levels["cutter"] == "worn" && j.levels["doc_mm"].get<double>() == 0.5)
        << j.label();
  const Study lists =
      parse(std::string(kStudy) + "exclude:\n  - {confinement_mpa: [10, 20], cutter: worn}\n");
  EXPECT_EQ(lists.jobs.size(), 12u - 4u);
}

TEST(StudyExpansion, ExtraPointsAndReplicates) {
  const Study s = parse(std::string(kStudy) +
                        "points:\n  - {doc_mm: 2.0, confinement_mpa: 40}\nreplicates: 2\n");
  ASSERT_EQ(s.jobs.size(), (12u + 1u) * 2u);
  EXPECT_EQ(s.jobs[0].params["seed"], 1);
  EXPECT_EQ(s.jobs[1].params["seed"], 2);
  EXPECT_NE(s.jobs[0].id, s.jobs[1].id);
  const JobSpec& last = s.jobs.back();
  EXPECT_DOUBLE_EQ(last.params["doc_mm"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(last.params["confinement_mpa"].get<double>(), 40.0);
  EXPECT_EQ(last.params["seed"], 2);
}

TEST(StudyExpansion, RepeatedPointsAreOneJob) {
  const Study s = parse(std::string(kStudy) +
                        "points:\n  - {doc_mm: 0.5, confinement_mpa: 0, cutter: sharp}\n");
  EXPECT_EQ(s.jobs.size(), 12u);
}

TEST(StudyExpansion, PassPlansAndOverlap) {
  const Study s = parse(R"(study: grooves
kind: cut
defaults: {dim: 3d, fidelity: test, doc_mm: 1}
factors:
  passes:
    - [{doc_mm: 1}, {doc_mm: 2}]
    - [{doc_mm: 1}, {doc_mm: 1, overlap_pct: 50}]
)");
  ASSERT_EQ(s.jobs.size(), 2u);
  const Params& deeper = s.jobs[0].params["passes"];
  EXPECT_DOUBLE_EQ(deeper[1]["doc_mm"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(deeper[1]["offset_mm"].get<double>(), 0.0);
  const Params& half = s.jobs[1].params["passes"];
  // 13 mm cutter at 1 mm DOC, back rake 15: groove width 2 sqrt(R^2 - (R - h)^2) ~ 6.9 mm.
  EXPECT_NEAR(half[1]["offset_mm"].get<double>(), 0.5 * 6.9, 0.15);
}

TEST(StudyExpansion, LabSeries) {
  const Study s = parse(R"(study: envelope
kind: lab
defaults: {dim: 2d, size_mm: 6}
factors:
  sigma3_mpa: [0, 5, 20]
)");
  ASSERT_EQ(s.jobs.size(), 3u);
  EXPECT_EQ(s.jobs[0].params["test"], "ucs");
  EXPECT_EQ(s.jobs[1].params["test"], "triaxial");
  EXPECT_DOUBLE_EQ(s.jobs[2].params["sigma3_mpa"].get<double>(), 20.0);
  // No rate given: the platens close at the default speed, 0.3 m/s / 6 mm in 2D.
  EXPECT_DOUBLE_EQ(s.jobs[0].params["strain_rate_per_s"].get<double>(), 0.3 / 6e-3);
}

// The plan counts the specimens a study still has to build, each key once, at one core's
// estimate a ball of the placed packing; a cached one costs nothing.
TEST(StudyExpansion, SpecimensToBuildCountEachUncachedKeyOnce) {
  // 24 jobs on two specimens: the test profile's 2D block is one per seed.
  const Study s = parse(std::string(kStudy) + "replicates: 2\n");
  std::set<std::string> keys;
  for (const JobSpec& j : s.jobs) keys.insert(j.specimen_key);
  ASSERT_GE(keys.size(), 2u);
  ASSERT_LT(keys.size(), s.jobs.size());
  std::vector<std::size_t> all(s.jobs.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const auto dir = std::filesystem::temp_directory_path() / "rockcut-study-specimens";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  double by_hand = 0.0;
  std::set<std::string> seen;
  for (const JobSpec& j : s.jobs) {
    EXPECT_DOUBLE_EQ(j.estimate.specimen_seconds,
                     estimate_generation_seconds(static_cast<double>(j.estimate.particles)));
    if (seen.insert(j.specimen_key).second) by_hand += j.estimate.specimen_seconds;
  }
  const SpecimenBuild none = specimens_to_build(s.jobs, all, dir.string());
  EXPECT_EQ(none.count, keys.size());
  EXPECT_DOUBLE_EQ(none.seconds, by_hand);
  EXPECT_GT(none.seconds, 0.0);
  // One of them in the cache: the others are still to build.
  const JobSpec& first = s.jobs.front();
  std::ofstream(dir / (first.specimen_key + ".h5")) << "x";
  const SpecimenBuild rest = specimens_to_build(s.jobs, all, dir.string());
  EXPECT_EQ(rest.count, keys.size() - 1);
  EXPECT_DOUBLE_EQ(rest.seconds, by_hand - first.estimate.specimen_seconds);
  // Only the jobs asked about count.
  EXPECT_EQ(specimens_to_build(s.jobs, {0}, dir.string()).count, 0u);
  std::filesystem::remove_all(dir);
}

TEST(StudySchema, UnknownFactorNamedWithLineAndColumn) {
  const std::string e = error_of(replaced(kStudy, "  cutter: [sharp, worn]", "  colour: [red]"));
  EXPECT_NE(e.find("s.yaml:13:3: factors.colour: unknown key"), std::string::npos) << e;
}

TEST(StudySchema, WrongTypeAndBoundsPointAtTheValue) {
  const std::string t = error_of(replaced(kStudy, "doc_mm: [0.5, 1.0]", "doc_mm: [0.5, deep]"));
  EXPECT_NE(t.find("s.yaml:12:17: factors.doc_mm[1]: Value type not permitted"), std::string::npos)
      << t;
  const std::string b = error_of(replaced(kStudy, "doc_mm: [0.5, 1.0]", "doc_mm: [-1, 1.0]"));
  EXPECT_NE(b.find("s.yaml:12:12: factors.doc_mm[0]: Expected number greater than"),
            std::string::npos)
      << b;
  // Quoted numbers are strings: the schema refuses them rather than guessing.
  const std::string q = error_of(replaced(kStudy, "cut_length_mm: 4", "cut_length_mm: \"4\""));
  EXPECT_NE(q.find("s.yaml:6:18: defaults.cut_length_mm"), std::string::npos) << q;
}

TEST(StudySchema, MissingRequiredKeyAndBadEnum) {
  const std::string m = error_of(replaced(kStudy, "kind: cut\n", ""));
  EXPECT_NE(m.find("kind"), std::string::npos) << m;
  const std::string k = error_of(replaced(kStudy, "kind: cut", "kind: drill"));
  EXPECT_NE(k.find("s.yaml:2:7: kind: not one of the allowed values"), std::string::npos) << k;
}

TEST(StudySchema, DuplicateKeysAndSyntaxErrorsAreRefused) {
  const std::string d =
      error_of(replaced(kStudy, "  fidelity: test\n", "  fidelity: test\n  fidelity: quick\n"));
  EXPECT_NE(d.find("s.yaml:6:3: key 'fidelity' is given twice (first at s.yaml:5:3)"),
            std::string::npos)
      << d;
  const std::string y = error_of("study: [unclosed\n");
  EXPECT_NE(y.find("YAML syntax error"), std::string::npos) << y;
}

TEST(StudySchema, UnknownCutterAndImpossibleJobNamed) {
  const std::string c =
      error_of(replaced(kStudy, "cutter: [sharp, worn]", "cutter: [sharp, hexagonal]"));
  EXPECT_NE(c.find("s.yaml:13:19: factors.cutter[1]: unknown cutter 'hexagonal'"),
            std::string::npos)
      << c;
  // DOC at or above half the 8 mm test block is refused before anything runs.
  const std::string d = error_of(replaced(kStudy, "doc_mm: [0.5, 1.0]", "doc_mm: [0.5, 5.0]"));
  EXPECT_NE(d.find("doc_mm"), std::string::npos) << d;
  EXPECT_NE(d.find("doc_mm=5.0"), std::string::npos) << d;
}

TEST(JobIdentity, StableAcrossKeyOrderAndNumberSpelling) {
  const Params a = resolve_cut_params({{"dim", "2d"}, {"doc_mm", 1}, {"fidelity", "test"}});
  const Params b = resolve_cut_params({{"fidelity", "test"}, {"doc_mm", 1.0}, {"dim", "2d"}});
  EXPECT_EQ(job_id(a), job_id(b));
  // Parameters that do not apply to the edge do not split identities.
  const Params c = resolve_cut_params(
      {{"dim", "2d"}, {"doc_mm", 1}, {"fidelity", "test"}, {"chamfer_angle_deg", 30}});
  EXPECT_EQ(job_id(a), job_id(c));
}

// A cut job with a value the key does not take is refused, and the error names the key.
void expect_refused_naming(const Params& given, const std::string& key) {
  try {
    resolve_cut_params(given);
    ADD_FAILURE() << "accepted: " << given.dump();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(JobIdentity, TheDefaultSetupIsNotStoredSoBlockJobsKeepTheirIdentities) {
  const Params block = resolve_cut_params({{"dim", "3d"}, {"fidelity", "test"}});
  const Params named =
      resolve_cut_params({{"dim", "3d"}, {"fidelity", "test"}, {"setup", "block"}});
  EXPECT_FALSE(block.contains("setup"));
  EXPECT_EQ(job_id(block), job_id(named));
  const Params slab = resolve_cut_params(
      {{"dim", "3d"}, {"fidelity", "test"}, {"cutter", "rectangular"}, {"setup", "slab"}});
  EXPECT_EQ(slab.at("setup"), "slab");
  EXPECT_NEAR(slab.at("block_width_mm").get<double>(), 10.0, 1e-9);  // the cutter's width
  expect_refused_naming({{"dim", "3d"}, {"setup", "box"}}, "setup");
}

// The mud on the cutter is stored only off the study's convention (contact forces), so the
// jobs that do not name it keep their identities; what the mud loads is always stored
// (rows of earlier physics lack it and were "touching"), its default on the 3D card (which
// carries a fitted pile edge) is the centres rule; both reach the job that runs.
TEST(JobIdentity, TheMudOptionsReachTheJobAndTheDefaultsNamedChangeNothing) {
  struct Option {
    std::string key, fallback, other;
    bool always_stored;
    std::function<std::string(const CutJob&)> of;
  };
  const std::vector<Option> options = {
      {"cutter_mud", "none", "pile", false, [](const CutJob& j) { return j.cutter_mud; }},
      {"confinement_loads", "permeable-pile-centres", "touching", true,
       [](const CutJob& j) { return j.confinement_loads; }}};
  const Params plain = resolve_cut_params({{"dim", "3d"}, {"fidelity", "test"}});
  for (const Option& o : options) {
    SCOPED_TRACE(o.key);
    const Params named =
        resolve_cut_params({{"dim", "3d"}, {"fidelity", "test"}, {o.key, o.fallback}});
    EXPECT_EQ(plain.contains(o.key), o.always_stored);
    if (o.always_stored) {
      EXPECT_EQ(plain.at(o.key), o.fallback);
    }
    EXPECT_EQ(job_id(plain), job_id(named));
    const Params other =
        resolve_cut_params({{"dim", "3d"}, {"fidelity", "test"}, {o.key, o.other}});
    EXPECT_EQ(other.at(o.key), o.other);
    EXPECT_NE(job_id(plain), job_id(other));
    EXPECT_EQ(o.of(*resolve_job("cut", other).cut), o.other);
    EXPECT_EQ(o.of(*resolve_job("cut", plain).cut), o.fallback);
    expect_refused_naming({{"dim", "3d"}, {o.key, "everywhere"}}, o.key);
  }
}

// The early stop is off unless a job asks for it: its target is stored only when on (the
// jobs that cut whole blocks keep their identities), its minimum travel only when given
// with a target, and both reach the job that runs; resolving the stored parameters again
// gives them back.
TEST(JobIdentity, ThePrecisionStopIsStoredOnlyWhenOn) {
  const Params plain = resolve_cut_params({{"dim", "3d"}, {"fidelity", "test"}});
  EXPECT_FALSE(plain.contains("precision_pct"));
  EXPECT_FALSE(plain.contains("min_steady_mm"));
  EXPECT_EQ(resolve_job("cut", plain).cut->precision.pct, 0.0);
  const Params off =
      resolve_cut_params({{"dim", "3d"}, {"fidelity", "test"}, {"precision_pct", 0}});
  EXPECT_EQ(job_id(off), job_id(plain));
  // With the stop off, a minimum travel changes nothing and is not stored.
  const Params off_travel = resolve_cut_params(
      {{"dim", "3d"}, {"fidelity", "test"}, {"precision_pct", 0}, {"min_steady_mm", 3}});
  EXPECT_EQ(job_id(off_travel), job_id(plain));
  const Params on = resolve_cut_params({{"dim", "3d"}, {"fidelity", "test"}, {"precision_pct", 5}});
  EXPECT_EQ(on.at("precision_pct").get<double>(), 5.0);
  EXPECT_NE(job_id(on), job_id(plain));
  EXPECT_EQ(resolve_job("cut", on).cut->precision.min_steady_travel,
            PrecisionTarget{}.min_steady_travel);
  const Params tight = resolve_cut_params(
      {{"dim", "3d"}, {"fidelity", "test"}, {"precision_pct", 2}, {"min_steady_mm", 3}});
  EXPECT_EQ(tight.at("min_steady_mm").get<double>(), 3.0);
  EXPECT_EQ(job_id(resolve_cut_params(tight)), job_id(tight));
  const CutJob job = *resolve_job("cut", tight).cut;
  EXPECT_NEAR(job.precision.min_steady_travel, 3e-3, 1e-15);
  EXPECT_EQ(job.precision.pct, 2.0);
  expect_refused_naming({{"dim", "3d"}, {"precision_pct", -1}}, "precision_pct");
  expect_refused_naming({{"dim", "3d"}, {"min_steady_mm", 0}}, "min_steady_mm");
}

// Where the centres rule's pile begins: stored only when above the surface (the plain
// centres rule keeps its identities), reaching the job in metres, and refused below the
// surface or with a rule it does not belong to.
TEST(JobIdentity, ThePileEdgeIsStoredOnlyAboveTheSurfaceAndOnlyForTheCentresRule) {
  const Params centres = resolve_cut_params(
      {{"dim", "3d"}, {"fidelity", "test"}, {"confinement_loads", "permeable-pile-centres"}});
  EXPECT_FALSE(centres.contains("pile_edge_mm"));
  const Params at_surface = resolve_cut_params({{"dim", "3d"},
                                                {"fidelity", "test"},
                                                {"confinement_loads", "permeable-pile-centres"},
                                                {"pile_edge_mm", 0}});
  EXPECT_EQ(job_id(at_surface), job_id(centres));
  const Params ribbon = resolve_cut_params({{"dim", "3d"},
                                            {"fidelity", "test"},
                                            {"confinement_loads", "permeable-pile-centres"},
                                            {"pile_edge_mm", 0.5}});
  EXPECT_EQ(ribbon.at("pile_edge_mm").get<double>(), 0.5);
  EXPECT_NE(job_id(ribbon), job_id(centres));
  EXPECT_NEAR(resolve_job("cut", ribbon).cut->pile_edge, 0.5e-3, 1e-15);
  EXPECT_EQ(resolve_job("cut", centres).cut->pile_edge, 0.0);
  expect_refused_naming(
      {{"dim", "3d"}, {"confinement_loads", "permeable-pile-centres"}, {"pile_edge_mm", -0.1}},
      "pile_edge_mm");
  expect_refused_naming(
      {{"dim", "3d"}, {"confinement_loads", "permeable-pile"}, {"pile_edge_mm", 0.5}},
      "pile_edge_mm");
  expect_refused_naming(
      {{"dim", "2d"}, {"confinement_loads", "permeable-pile"}, {"pile_edge_mm", 0.5}},
      "pile_edge_mm");
  // The 2D card carries an edge too, so a 2D job cuts with the centres rule by default and
  // may name its own edge.
  const Params flat =
      resolve_cut_params({{"dim", "2d"}, {"fidelity", "test"}, {"pile_edge_mm", 0.5}});
  EXPECT_NEAR(resolve_job("cut", flat).cut->pile_edge, 0.5e-3, 1e-15);
}

// The mud's rule by default is the card's: the centres rule, with the card's edge, on a card
// that carries one (both shipped cards: the edges fitted on the calibration subset, E32 and
// E39); the permeable pile on one without (PFC's start cards). A job naming another rule
// cuts without it.
TEST(JobIdentity, ACardWithAPileEdgeCutsWithTheCentresRuleByDefault) {
  const std::string dir = ROCKCUT_SOURCE_DIR "/materials";
  const Material card3 = load_material("vosges-3d", dir);
  const Material card2 = load_material("vosges-2d", dir);
  const Material start2 = load_material("pfc-vosges-2d", dir);
  ASSERT_GT(card3.pile_edge, 0.0);
  ASSERT_GT(card2.pile_edge, 0.0);
  ASSERT_EQ(start2.pile_edge, 0.0);
  EXPECT_EQ(default_confinement_loads(card3), "permeable-pile-centres");
  EXPECT_EQ(default_confinement_loads(card2), "permeable-pile-centres");
  EXPECT_EQ(default_confinement_loads(start2), std::string(kDefaultConfinementLoads));
  const Params three = resolve_cut_params({{"dim", "3d"}, {"fidelity", "test"}});
  EXPECT_EQ(three.at("confinement_loads"), "permeable-pile-centres");
  EXPECT_FALSE(three.contains("pile_edge_mm"));  // the card's, not the job's
  EXPECT_EQ(effective_pile_edge(*resolve_job("cut", three).cut), card3.pile_edge);
  const Params two = resolve_cut_params({{"dim", "2d"}, {"fidelity", "test"}});
  EXPECT_EQ(two.at("confinement_loads"), "permeable-pile-centres");
  EXPECT_EQ(effective_pile_edge(*resolve_job("cut", two).cut), card2.pile_edge);
  const Params pfc =
      resolve_cut_params({{"dim", "2d"}, {"fidelity", "test"}, {"material", "pfc-vosges-2d"}});
  EXPECT_EQ(pfc.at("confinement_loads"), "permeable-pile");
  EXPECT_EQ(effective_pile_edge(*resolve_job("cut", pfc).cut), 0.0);
  const Params plain_pile = resolve_cut_params(
      {{"dim", "3d"}, {"fidelity", "test"}, {"confinement_loads", "permeable-pile"}});
  EXPECT_NE(job_id(plain_pile), job_id(three));
  EXPECT_EQ(effective_pile_edge(*resolve_job("cut", plain_pile).cut), 0.0);
}

// A block length is stored only when given (the profile's block keeps its identities),
// reaches the block the job cuts, and must leave room for the cut.
TEST(JobIdentity, ABlockLengthIsStoredOnlyWhenGiven) {
  const Params plain = resolve_cut_params({{"dim", "3d"}, {"fidelity", "test"}});
  EXPECT_FALSE(plain.contains("block_length_mm"));
  const Params longer = resolve_cut_params(
      {{"dim", "3d"}, {"fidelity", "test"}, {"block_length_mm", 20}, {"cut_length_mm", 12}});
  EXPECT_NEAR(longer.at("block_length_mm").get<double>(), 20.0, 1e-12);
  EXPECT_NE(job_id(plain), job_id(longer));
  const CutBlock b = plan_cut_block(*resolve_job("cut", longer).cut);
  EXPECT_NEAR(b.length, 20e-3, 1e-15);
  EXPECT_NEAR(b.cut_length, 12e-3, 1e-15);
  EXPECT_NEAR(plan_cut_block(*resolve_job("cut", plain).cut).length, 12e-3,
              1e-15);  // the test profile's
  EXPECT_THROW(resolve_cut_params({{"dim", "3d"}, {"block_length_mm", 0}}), std::invalid_argument);
  // The test profile's 5 mm cut does not fit a 6 mm block.
  EXPECT_THROW(resolve_cut_params({{"dim", "3d"}, {"fidelity", "test"}, {"block_length_mm", 6}}),
               std::invalid_argument);
}

TEST(JobIdentity, PinnedForFixedParameters) {
  // The hash of the canonical text and the physics version: changes only on purpose
  // (bump kPhysicsVersion and update this number).
  const Params p = {{"kind", "cut"}, {"doc_mm", 1.0}, {"seed", 1}};
  EXPECT_EQ(job_id(p), job_id(Params::parse(p.dump())));
  EXPECT_EQ(job_id(p).size(), 16u);
  EXPECT_EQ(job_id(p), "eb0adc0fe98b102c");
}

TEST(JobIdentity, EveryParameterMovesIt) {
  const Params base = resolve_cut_params({{"dim", "3d"}, {"fidelity", "test"}});
  const std::string id = job_id(base);
  const std::vector<std::pair<std::string, Params>> changes = {
      {"doc_mm", 1.5},       {"back_rake_deg", 20},     {"side_rake_deg", 10},
      {"velocity_m_s", 2},   {"confinement_mpa", 5},    {"seed", 2},
      {"fidelity", "quick"}, {"cutter", "rectangular"}, {"edge", "chamfered"},
      {"diameter_mm", 16},   {"cut_length_mm", 3},      {"setup", "slab"}};
  for (const auto& [k, v] : changes) {
    Params given = {{"dim", "3d"}, {"fidelity", "test"}};
    given[k] = v;
    EXPECT_NE(job_id(resolve_cut_params(given)), id) << k;
  }
}

}  // namespace
}  // namespace rockcut
