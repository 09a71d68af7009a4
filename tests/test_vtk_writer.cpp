// VTK XML snapshots (.vtp, .pvd): well-formed XML, the right counts and arrays, values
// that read back exactly, empty inputs, atomic writes, the damage per ball of a run, and,
// where Python's vtk module is installed, a read-back through VTK's own reader.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/engine/dimension.h"
#include "core/engine/simulation.h"
#include "core/engine/walls.h"
#include "core/io/vtk_writer.h"
#include "tests/support.h"

namespace rockcut {
namespace {

namespace fs = std::filesystem;

// --- a minimal XML reader: elements, attributes, text; throws on malformed input ---------

struct XmlNode {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::string text;
  std::vector<XmlNode> children;

  const std::string& attr(const std::string& key) const {
    const auto it = attrs.find(key);
    if (it == attrs.end()) throw std::runtime_error("<" + name + "> has no attribute " + key);
    return it->second;
  }
  // The first direct child called `child_name`, or nullptr.
  const XmlNode* child(const std::string& child_name) const {
    for (const XmlNode& c : children) {
      if (c.name == child_name) return &c;
    }
    return nullptr;
  }
  // The DataArray child named `array_name`, or nullptr.
  const XmlNode* array(const std::string& array_name) const {
    for (const XmlNode& c : children) {
      if (c.name == "DataArray" && c.attrs.count("Name") && c.attrs.at("Name") == array_name)
        return &c;
    }
    return nullptr;
  }
  std::vector<std::string> tokens() const {
    std::istringstream in(text);
    return {std::istream_iterator<std::string>(in), std::istream_iterator<std::string>()};
  }
  std::vector<double> numbers() const {
    std::vector<double> out;
    for (const std::string& t : tokens()) out.push_back(std::stod(t));
    return out;
  }
};

class XmlParser {
 public:
  explicit XmlParser(std::string s) : s_(std::move(s)) {}

  XmlNode parse() {
    skip_space();
    if (s_.compare(pos_, 5, "<?xml") == 0) {
      const std::size_t end = s_.find("?>", pos_);
      if (end == std::string::npos) fail("unterminated prolog");
      pos_ = end + 2;
    }
    skip_space();
    XmlNode root = element();
    skip_space();
    if (pos_ != s_.size()) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("XML: " + what + " at offset " + std::to_string(pos_));
  }
  bool at_end() const { return pos_ >= s_.size(); }
  void skip_space() {
    while (!at_end() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  void expect(char c) {
    if (at_end() || s_[pos_] != c) fail(std::string("expected '") + c + "'");
    ++pos_;
  }
  std::string name() {
    const std::size_t start = pos_;
    while (!at_end() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_' ||
                         s_[pos_] == '-' || s_[pos_] == ':' || s_[pos_] == '.'))
      ++pos_;
    if (pos_ == start) fail("expected a name");
    return s_.substr(start, pos_ - start);
  }
  // Reads up to (not including) `stop`, decoding entities; '<' is never allowed.
  std::string chars(char stop) {
    std::string out;
    while (!at_end() && s_[pos_] != stop) {
      const char c = s_[pos_];
      if (c == '<' && stop != '<') fail("'<' in a value");
      if (c == '&') {
        static const std::pair<const char*, char> kEntities[] = {
            {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
        bool known = false;
        for (const auto& [entity, value] : kEntities) {
          const std::string e(entity);
          if (s_.compare(pos_, e.size(), e) == 0) {
            out += value;
            pos_ += e.size();
            known = true;
            break;
          }
        }
        if (!known) fail("unknown entity");
        continue;
      }
      out += c;
      ++pos_;
    }
    return out;
  }
  XmlNode element() {
    XmlNode n;
    expect('<');
    n.name = name();
    for (;;) {
      skip_space();
      if (at_end()) fail("unterminated tag");
      if (s_[pos_] == '/') {
        ++pos_;
        expect('>');
        return n;
      }
      if (s_[pos_] == '>') {
        ++pos_;
        break;
      }
      const std::string key = name();
      skip_space();
      expect('=');
      skip_space();
      if (at_end() || (s_[pos_] != '"' && s_[pos_] != '\'')) fail("unquoted attribute");
      const char quote = s_[pos_++];
      std::string value = chars(quote);
      expect(quote);
      if (!n.attrs.emplace(key, std::move(value)).second) fail("duplicate attribute " + key);
    }
    for (;;) {
      if (at_end()) fail("unclosed <" + n.name + ">");
      if (s_.compare(pos_, 2, "</") == 0) {
        pos_ += 2;
        if (name() != n.name) fail("mismatched </...> for <" + n.name + ">");
        skip_space();
        expect('>');
        return n;
      }
      if (s_[pos_] == '<') {
        n.children.push_back(element());
      } else {
        n.text += chars('<');
      }
    }
  }

  std::string s_;
  std::size_t pos_ = 0;
};

using testing_support::read_text;

XmlNode parse_file(const std::string& path) { return XmlParser(read_text(path)).parse(); }

// The one Piece of a PolyData file, checked for its frame.
const XmlNode& piece_of(const XmlNode& root) {
  EXPECT_EQ(root.name, "VTKFile");
  EXPECT_EQ(root.attr("type"), "PolyData");
  const XmlNode* poly = root.child("PolyData");
  if (poly == nullptr) throw std::runtime_error("no <PolyData>");
  const XmlNode* piece = poly->child("Piece");
  if (piece == nullptr) throw std::runtime_error("no <Piece>");
  return *piece;
}

std::size_t count_attr(const XmlNode& n, const std::string& key) {
  return static_cast<std::size_t>(std::stoull(n.attr(key)));
}

// Token count of a named DataArray under `section` (PointData, CellData, Verts...).
std::size_t tokens_in(const XmlNode& piece, const std::string& section, const std::string& name) {
  const XmlNode* s = piece.child(section);
  if (s == nullptr) throw std::runtime_error("no <" + section + ">");
  const XmlNode* a = s->array(name);
  if (a == nullptr) throw std::runtime_error("no array " + name + " in " + section);
  return a->tokens().size();
}

std::vector<double> numbers_in(const XmlNode& piece, const std::string& section,
                               const std::string& name) {
  const XmlNode* s = piece.child(section);
  if (s == nullptr) throw std::runtime_error("no <" + section + ">");
  const XmlNode* a = s->array(name);
  if (a == nullptr) throw std::runtime_error("no array " + name + " in " + section);
  return a->numbers();
}

std::vector<double> point_coords(const XmlNode& piece) {
  const XmlNode* pts = piece.child("Points");
  if (pts == nullptr || pts->children.size() != 1) throw std::runtime_error("bad <Points>");
  EXPECT_EQ(pts->children[0].attr("NumberOfComponents"), "3");
  return pts->children[0].numbers();
}

// --- fixtures -----------------------------------------------------------------------------

using VtkWriterTest = testing_support::ScratchDirTest;

ParticleSnapshot three_balls() {
  ParticleSnapshot s;
  s.x = {Vec3(0.0, 0.0, 0.0), Vec3(1e-3, -2e-3, 3.5e-3), Vec3(1.0 / 3.0, 0.1, -0.2)};
  s.v = {Vec3(3.0, 4.0, 0.0), Vec3::Zero(), Vec3(-1e-7, 2e-7, 0.0)};
  s.radius = {1e-3, 1.5e-3, 0.7e-3};
  s.zone = {0, 2, -1};
  s.damage = {0.0, 0.5, 1.0};
  s.id = {7, 3, 11};
  return s;
}

std::vector<MeshFace> three_faces() {
  std::vector<MeshFace> faces(3);
  faces[0].name = "cutting_face";
  faces[0].triangles = {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
                        {Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}};
  faces[0].force = Vec3(10.0, -2.0, 3.0);
  faces[1].name = "chamfer <&\"'>";
  faces[1].segments = {{Vec3(0, 0, 1), Vec3(0, 0, 2)}};
  faces[1].force = Vec3(0.5, 0.0, -0.25);
  faces[2].name = "flat";
  faces[2].triangles = {{Vec3(2, 0, 0), Vec3(3, 0, 0), Vec3(2, 0, 1)}};
  faces[2].segments = {{Vec3(5, 0, 0), Vec3(6, 0, 0)}};
  faces[2].force = Vec3(0.0, 0.0, 1.0);
  return faces;
}

// --- particles ----------------------------------------------------------------------------

TEST_F(VtkWriterTest, ParticlesHaveCountsArraysAndExactValues) {
  const ParticleSnapshot s = three_balls();
  write_particles_vtp(s, file("p.vtp"));
  const XmlNode root = parse_file(file("p.vtp"));
  const XmlNode& piece = piece_of(root);
  EXPECT_EQ(count_attr(piece, "NumberOfPoints"), 3u);
  EXPECT_EQ(count_attr(piece, "NumberOfVerts"), 3u);
  EXPECT_EQ(count_attr(piece, "NumberOfLines"), 0u);
  EXPECT_EQ(count_attr(piece, "NumberOfPolys"), 0u);

  EXPECT_EQ(tokens_in(piece, "PointData", "radius"), 3u);
  EXPECT_EQ(tokens_in(piece, "PointData", "velocity"), 9u);
  EXPECT_EQ(tokens_in(piece, "PointData", "speed"), 3u);
  EXPECT_EQ(tokens_in(piece, "PointData", "zone"), 3u);
  EXPECT_EQ(tokens_in(piece, "PointData", "damage"), 3u);
  EXPECT_EQ(tokens_in(piece, "PointData", "id"), 3u);
  EXPECT_EQ(piece.child("PointData")->array("velocity")->attr("NumberOfComponents"), "3");

  EXPECT_EQ(numbers_in(piece, "PointData", "radius"), s.radius);
  EXPECT_EQ(numbers_in(piece, "PointData", "speed"),
            (std::vector<double>{5.0, 0.0, s.v[2].norm()}));
  EXPECT_EQ(numbers_in(piece, "PointData", "zone"), (std::vector<double>{0, 2, -1}));
  EXPECT_EQ(numbers_in(piece, "PointData", "damage"), s.damage);
  EXPECT_EQ(numbers_in(piece, "PointData", "id"), (std::vector<double>{7, 3, 11}));
  const std::vector<double> xyz = point_coords(piece);
  ASSERT_EQ(xyz.size(), 9u);
  for (std::size_t k = 0; k < 9; ++k) EXPECT_EQ(xyz[k], s.x[k / 3][k % 3]) << k;
  const std::vector<double> v = numbers_in(piece, "PointData", "velocity");
  for (std::size_t k = 0; k < 9; ++k) EXPECT_EQ(v[k], s.v[k / 3][k % 3]) << k;

  EXPECT_EQ(numbers_in(piece, "Verts", "connectivity"), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(numbers_in(piece, "Verts", "offsets"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(files_in_dir(), 1u);  // no temporary left beside it
}

TEST_F(VtkWriterTest, ParticlesOptionalFieldsDefaultAndSizesAreChecked) {
  ParticleSnapshot s;
  s.x = {Vec3(1, 2, 3), Vec3(4, 5, 6)};
  s.radius = {0.1, 0.2};
  write_particles_vtp(s, file("p.vtp"));
  const XmlNode root = parse_file(file("p.vtp"));
  const XmlNode& piece = piece_of(root);
  EXPECT_EQ(numbers_in(piece, "PointData", "velocity"), std::vector<double>(6, 0.0));
  EXPECT_EQ(numbers_in(piece, "PointData", "zone"), std::vector<double>(2, 0.0));
  EXPECT_EQ(numbers_in(piece, "PointData", "damage"), std::vector<double>(2, 0.0));
  EXPECT_EQ(numbers_in(piece, "PointData", "id"), (std::vector<double>{0, 1}));

  ParticleSnapshot bad = s;
  bad.radius.pop_back();
  EXPECT_THROW(write_particles_vtp(bad, file("bad.vtp")), std::invalid_argument);
  bad = s;
  bad.damage = {0.0};
  EXPECT_THROW(write_particles_vtp(bad, file("bad.vtp")), std::invalid_argument);
  EXPECT_FALSE(fs::exists(file("bad.vtp")));
  EXPECT_EQ(files_in_dir(), 1u);
}

TEST_F(VtkWriterTest, EmptyParticlesMakeAValidFile) {
  write_particles_vtp(ParticleSnapshot{}, file("p.vtp"));
  const XmlNode root = parse_file(file("p.vtp"));
  const XmlNode& piece = piece_of(root);
  EXPECT_EQ(count_attr(piece, "NumberOfPoints"), 0u);
  EXPECT_EQ(count_attr(piece, "NumberOfVerts"), 0u);
  for (const char* name : {"radius", "velocity", "speed", "zone", "damage", "id"})
    EXPECT_EQ(tokens_in(piece, "PointData", name), 0u) << name;
  EXPECT_EQ(point_coords(piece).size(), 0u);
  EXPECT_EQ(tokens_in(piece, "Verts", "connectivity"), 0u);
}

TEST_F(VtkWriterTest, NonFiniteValuesStayReadable) {
  ParticleSnapshot s;
  s.x = {Vec3(std::nan(""), 0.0, 0.0)};
  s.radius = {std::numeric_limits<double>::infinity()};
  write_particles_vtp(s, file("p.vtp"));
  const XmlNode piece = piece_of(parse_file(file("p.vtp")));
  EXPECT_EQ(numbers_in(piece, "PointData", "radius"),
            std::vector<double>{std::numeric_limits<double>::max()});
  EXPECT_EQ(point_coords(piece)[0], 0.0);
}

TEST_F(VtkWriterTest, RewritingReplacesTheFile) {
  ParticleSnapshot s = three_balls();
  write_particles_vtp(s, file("p.vtp"));
  s = ParticleSnapshot{};
  s.x = {Vec3::Zero()};
  s.radius = {2.0};
  write_particles_vtp(s, file("p.vtp"));
  EXPECT_EQ(count_attr(piece_of(parse_file(file("p.vtp"))), "NumberOfPoints"), 1u);
  EXPECT_EQ(files_in_dir(), 1u);
  EXPECT_THROW(write_particles_vtp(s, file("no_such_dir/p.vtp")), std::runtime_error);
}

// --- cracks -------------------------------------------------------------------------------

TEST_F(VtkWriterTest, CracksAreLineCellsWithModeAndTime) {
  const std::vector<CrackLine> cracks = {
      {Vec3(0, 0, 0), Vec3(1e-3, 0, 0), 1, 0.25},
      {Vec3(0, 1e-3, 0), Vec3(0, 2e-3, 5e-4), 2, 1.5e-6},
  };
  write_cracks_vtp(cracks, file("c.vtp"));
  const XmlNode piece = piece_of(parse_file(file("c.vtp")));
  EXPECT_EQ(count_attr(piece, "NumberOfPoints"), 4u);
  EXPECT_EQ(count_attr(piece, "NumberOfLines"), 2u);
  EXPECT_EQ(count_attr(piece, "NumberOfVerts"), 0u);
  EXPECT_EQ(numbers_in(piece, "CellData", "mode"), (std::vector<double>{1, 2}));
  EXPECT_EQ(numbers_in(piece, "CellData", "time"), (std::vector<double>{0.25, 1.5e-6}));
  EXPECT_EQ(numbers_in(piece, "Lines", "connectivity"), (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(numbers_in(piece, "Lines", "offsets"), (std::vector<double>{2, 4}));
  const std::vector<double> xyz = point_coords(piece);
  ASSERT_EQ(xyz.size(), 12u);
  EXPECT_EQ(xyz[3], 1e-3);
  EXPECT_EQ(xyz[11], 5e-4);
}

TEST_F(VtkWriterTest, NoCracksMakeAValidFile) {
  write_cracks_vtp({}, file("c.vtp"));
  const XmlNode piece = piece_of(parse_file(file("c.vtp")));
  EXPECT_EQ(count_attr(piece, "NumberOfPoints"), 0u);
  EXPECT_EQ(count_attr(piece, "NumberOfLines"), 0u);
  EXPECT_EQ(tokens_in(piece, "CellData", "mode"), 0u);
  EXPECT_EQ(tokens_in(piece, "CellData", "time"), 0u);
}

// --- mesh ---------------------------------------------------------------------------------

// Decodes an ASCII VTK string array: character codes, each string ended by 0.
std::vector<std::string> decode_strings(const XmlNode& a) {
  std::vector<std::string> out(1);
  for (const std::string& t : a.tokens()) {
    const int c = std::stoi(t);
    if (c == 0) {
      out.emplace_back();
    } else {
      out.back() += static_cast<char>(c);
    }
  }
  out.pop_back();
  return out;
}

TEST_F(VtkWriterTest, MeshHasSegmentsFirstThenTrianglesWithFaceData) {
  const std::vector<MeshFace> faces = three_faces();
  write_mesh_vtp(faces, file("m.vtp"));
  const XmlNode root = parse_file(file("m.vtp"));
  const XmlNode& piece = piece_of(root);
  // 2 segments (4 points) + 3 triangles (9 points).
  EXPECT_EQ(count_attr(piece, "NumberOfPoints"), 13u);
  EXPECT_EQ(count_attr(piece, "NumberOfLines"), 2u);
  EXPECT_EQ(count_attr(piece, "NumberOfPolys"), 3u);
  // Cells in VTK order: the lines of faces 1 and 2, then the triangles of faces 0, 0, 2.
  EXPECT_EQ(numbers_in(piece, "CellData", "face_id"), (std::vector<double>{1, 2, 0, 0, 2}));
  const std::vector<double> force = numbers_in(piece, "CellData", "force");
  ASSERT_EQ(force.size(), 15u);
  const int order[] = {1, 2, 0, 0, 2};
  for (std::size_t c = 0; c < 5; ++c) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(force[3 * c + k], faces[order[c]].force[k]);
  }
  EXPECT_EQ(numbers_in(piece, "Lines", "connectivity"), (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(numbers_in(piece, "Polys", "connectivity"),
            (std::vector<double>{4, 5, 6, 7, 8, 9, 10, 11, 12}));
  EXPECT_EQ(numbers_in(piece, "Polys", "offsets"), (std::vector<double>{3, 6, 9}));
  const std::vector<double> xyz = point_coords(piece);
  ASSERT_EQ(xyz.size(), 39u);
  EXPECT_EQ(xyz[3 * 2 + 0], 5.0);   // first point of face 2's segment
  EXPECT_EQ(xyz[3 * 11 + 0], 3.0);  // second point of face 2's triangle

  const XmlNode* field = root.child("PolyData")->child("FieldData");
  ASSERT_NE(field, nullptr);
  const XmlNode* names = field->array("face_names");
  ASSERT_NE(names, nullptr);
  EXPECT_EQ(names->attr("type"), "String");
  EXPECT_EQ(names->attr("NumberOfTuples"), "3");
  EXPECT_EQ(decode_strings(*names),
            (std::vector<std::string>{"cutting_face", "chamfer <&\"'>", "flat"}));
  const XmlNode* face_force = field->array("face_force");
  ASSERT_NE(face_force, nullptr);
  EXPECT_EQ(face_force->numbers(), (std::vector<double>{10, -2, 3, 0.5, 0, -0.25, 0, 0, 1}));
}

TEST_F(VtkWriterTest, EmptyMeshMakesAValidFile) {
  write_mesh_vtp({}, file("m.vtp"));
  const XmlNode root = parse_file(file("m.vtp"));
  const XmlNode& piece = piece_of(root);
  EXPECT_EQ(count_attr(piece, "NumberOfPoints"), 0u);
  EXPECT_EQ(count_attr(piece, "NumberOfLines"), 0u);
  EXPECT_EQ(count_attr(piece, "NumberOfPolys"), 0u);
  EXPECT_EQ(tokens_in(piece, "CellData", "face_id"), 0u);
  EXPECT_EQ(tokens_in(piece, "CellData", "force"), 0u);
}

TEST_F(VtkWriterTest, MeshFacesGroupAWallSetsFacesByName) {
  WallSet w;
  const int cutter = w.add_wall("cutter", 1e8, 1.0, 0.0);
  const int floor = w.add_wall("floor", 1e8, 1.0, 0.0);
  const int t0 = w.add_triangle(cutter, "face", Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0));
  const int s0 = w.add_segment(cutter, "edge", Vec3(0, 0, 0), Vec3(0, 0, 1));
  const int t1 = w.add_triangle(cutter, "face", Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0));
  w.add_plane(floor, "ground", Vec3::Zero(), Vec3::UnitZ());
  const int s1 = w.add_segment(floor, "rail", Vec3(0, 0, 0), Vec3(1, 0, 0));
  w.faces()[t0].force = Vec3(1, 2, 3);
  w.faces()[t1].force = Vec3(10, 20, 30);
  w.faces()[s0].force = Vec3(-1, 0, 0);
  w.faces()[s1].force = Vec3(0, 0, 5);

  const std::vector<MeshFace> all = mesh_faces(w);
  ASSERT_EQ(all.size(), 3u);  // the plane has no extent
  EXPECT_EQ(all[0].name, "face");
  EXPECT_EQ(all[0].triangles.size(), 2u);
  EXPECT_EQ(all[0].force, Vec3(11, 22, 33));
  EXPECT_EQ(all[0].triangles[1][1], Vec3(1, 1, 0));
  EXPECT_EQ(all[1].name, "edge");
  EXPECT_EQ(all[1].segments.size(), 1u);
  EXPECT_EQ(all[2].name, "rail");

  const std::vector<MeshFace> only_cutter = mesh_faces(w, cutter);
  ASSERT_EQ(only_cutter.size(), 2u);
  EXPECT_EQ(only_cutter[1].force, Vec3(-1, 0, 0));
}

// --- pvd ----------------------------------------------------------------------------------

TEST_F(VtkWriterTest, PvdListsEntriesInOrder) {
  const std::vector<std::pair<double, std::string>> entries = {
      {0.0, "particles_0000.vtp"}, {0.5, "particles_0001.vtp"}, {1.25, "a&b/particles_0002.vtp"}};
  write_pvd(entries, file("particles.pvd"));
  const XmlNode root = parse_file(file("particles.pvd"));
  EXPECT_EQ(root.name, "VTKFile");
  EXPECT_EQ(root.attr("type"), "Collection");
  const XmlNode* coll = root.child("Collection");
  ASSERT_NE(coll, nullptr);
  ASSERT_EQ(coll->children.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const XmlNode& d = coll->children[k];
    EXPECT_EQ(d.name, "DataSet");
    EXPECT_EQ(std::stod(d.attr("timestep")), entries[k].first);
    EXPECT_EQ(d.attr("file"), entries[k].second);
    EXPECT_EQ(d.attr("part"), "0");
  }

  write_pvd({}, file("empty.pvd"));
  const XmlNode empty = parse_file(file("empty.pvd"));
  ASSERT_NE(empty.child("Collection"), nullptr);
  EXPECT_TRUE(empty.child("Collection")->children.empty());
}

// --- damage from a run --------------------------------------------------------------------

SimulationParams quiet_params() {
  SimulationParams p;
  p.local_damping = 0.0;
  p.threads = 1;
  p.domain_lo = Vec3::Constant(-0.05);
  p.domain_hi = Vec3::Constant(0.05);
  return p;
}

// Balls 0-1 share a bond of zero tensile strength (it breaks on its first step as the
// balls move apart), balls 1-2 one that never breaks: damage 1, 1/2, 0.
TEST(VtkDamage, DamagePerBallCountsBrokenOverInstalledBonds) {
  constexpr double kR = 1e-3, kHuge = 1e30;
  Simulation<Space3D> sim(quiet_params());
  sim.add_particle(Vec3(-2 * kR, 0, 0), kR);
  sim.add_particle(Vec3(0, 0, 0), kR);
  sim.add_particle(Vec3(2 * kR, 0, 0), kR);
  sim.add_bond(0, 1, kR, 0.0, kHuge);
  sim.add_bond(1, 2, kR, kHuge, kHuge);
  EXPECT_EQ(damage_per_ball(sim), (std::vector<double>{0.0, 0.0, 0.0}));

  sim.particles().v[0] = Vec3(-0.01, 0, 0);
  sim.run(5);
  ASSERT_EQ(sim.intact_bonds(), 1u);
  EXPECT_EQ(damage_per_ball(sim), (std::vector<double>{1.0, 0.5, 0.0}));

  const std::vector<CrackLine> lines = crack_lines(sim);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].mode, 1);
  EXPECT_EQ(lines[0].a, sim.particles().x[0]);
  EXPECT_EQ(lines[0].b, sim.particles().x[1]);

  const ParticleSnapshot s = particle_snapshot(sim);
  EXPECT_EQ(s.x.size(), 3u);
  EXPECT_EQ(s.damage, (std::vector<double>{1.0, 0.5, 0.0}));
}

TEST(VtkDamage, BallsWithoutBondsHaveNoDamage) {
  Simulation<Space3D> sim(quiet_params());
  sim.add_particle(Vec3::Zero(), 1e-3);
  sim.add_particle(Vec3(0.01, 0, 0), 1e-3);
  EXPECT_EQ(damage_per_ball(sim), (std::vector<double>{0.0, 0.0}));
  Simulation<Space3D> none(quiet_params());
  EXPECT_TRUE(damage_per_ball(none).empty());
}

// --- read back through VTK itself, where Python's vtk module is installed -----------------

constexpr const char* kVtkScript = R"PY(
import json, sys
try:
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.vtkCommonCore import vtkStringArray
except Exception:
    sys.exit(77)

def arrays(data):
    out = {}
    for k in range(data.GetNumberOfArrays()):
        a = data.GetAbstractArray(k)
        if isinstance(a, vtkStringArray):
            out[a.GetName()] = [a.GetValue(t) for t in range(a.GetNumberOfValues())]
        else:
            n = a.GetNumberOfComponents()
            out[a.GetName()] = [a.GetComponent(t, c) for t in range(a.GetNumberOfTuples())
                                for c in range(n)]
    return out

result = {}
for path in sys.argv[1:]:
    errors = []
    r = vtkXMLPolyDataReader()
    r.AddObserver("ErrorEvent", lambda o, e: errors.append(e))
    r.AddObserver("WarningEvent", lambda o, e: errors.append(e))
    r.SetFileName(path)
    r.Update()
    d = r.GetOutput()
    result[path] = {
        "errors": len(errors),
        "points": d.GetNumberOfPoints(),
        "verts": d.GetNumberOfVerts(),
        "lines": d.GetNumberOfLines(),
        "polys": d.GetNumberOfPolys(),
        "point_data": arrays(d.GetPointData()),
        "cell_data": arrays(d.GetCellData()),
        "field_data": arrays(d.GetFieldData()),
    }
print(json.dumps(result))
)PY";

TEST_F(VtkWriterTest, ReaderReadsTheFiles) {
  write_particles_vtp(three_balls(), file("p.vtp"));
  write_particles_vtp(ParticleSnapshot{}, file("p0.vtp"));
  write_cracks_vtp({{Vec3(0, 0, 0), Vec3(1, 0, 0), 2, 0.5}}, file("c.vtp"));
  write_cracks_vtp({}, file("c0.vtp"));
  write_mesh_vtp(three_faces(), file("m.vtp"));
  write_mesh_vtp({}, file("m0.vtp"));
  {
    std::ofstream script(file("read.py"));
    script << kVtkScript;
  }
  nlohmann::json out;
  bool found = false;
  for (const char* python : {"python3", "/usr/bin/python3"}) {
    const std::string cmd = std::string(python) + " " + file("read.py") + " " + file("p.vtp") +
                            " " + file("p0.vtp") + " " + file("c.vtp") + " " + file("c0.vtp") +
                            " " + file("m.vtp") + " " + file("m0.vtp") + " > " + file("out.json") +
                            " 2> " + file("err.txt");
    const int rc = std::system(cmd.c_str());
    if (rc != -1 && WIFEXITED(rc) && WEXITSTATUS(rc) == 0) {
      out = nlohmann::json::parse(read_text(file("out.json")));
      found = true;
      break;
    }
  }
  if (!found) GTEST_SKIP() << "Python's vtk module is not installed";

  const auto& p = out[file("p.vtp")];
  EXPECT_EQ(p["errors"], 0);
  EXPECT_EQ(p["points"], 3);
  EXPECT_EQ(p["verts"], 3);
  for (const char* name : {"radius", "velocity", "speed", "zone", "damage", "id"})
    EXPECT_TRUE(p["point_data"].contains(name)) << name;
  EXPECT_EQ(p["point_data"]["velocity"].size(), 9u);
  EXPECT_EQ(p["point_data"]["radius"][1].get<double>(), 1.5e-3);
  EXPECT_EQ(p["point_data"]["zone"][2].get<double>(), -1.0);

  const auto& c = out[file("c.vtp")];
  EXPECT_EQ(c["errors"], 0);
  EXPECT_EQ(c["points"], 2);
  EXPECT_EQ(c["lines"], 1);
  EXPECT_EQ(c["cell_data"]["mode"][0].get<double>(), 2.0);
  EXPECT_EQ(c["cell_data"]["time"][0].get<double>(), 0.5);

  const auto& m = out[file("m.vtp")];
  EXPECT_EQ(m["errors"], 0);
  EXPECT_EQ(m["points"], 13);
  EXPECT_EQ(m["lines"], 2);
  EXPECT_EQ(m["polys"], 3);
  EXPECT_EQ(m["cell_data"]["face_id"].size(), 5u);
  EXPECT_EQ(m["cell_data"]["force"].size(), 15u);
  EXPECT_EQ(m["field_data"]["face_names"],
            (std::vector<std::string>{"cutting_face", "chamfer <&\"'>", "flat"}));
  EXPECT_EQ(m["field_data"]["face_force"].size(), 9u);

  for (const char* empty : {"p0.vtp", "c0.vtp", "m0.vtp"}) {
    const auto& e = out[file(empty)];
    EXPECT_EQ(e["errors"], 0) << empty;
    EXPECT_EQ(e["points"], 0) << empty;
  }
}

}  // namespace
}  // namespace rockcut
