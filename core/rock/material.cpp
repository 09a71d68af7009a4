// Material cards: YAML in engineering units <-> rockcut::Material in SI.
//
// Numbers are converted by moving the decimal point in the text ("4" GPa is read as
// "4e9" Pa) instead of multiplying by 1e9, so a card value is the correctly rounded SI
// value and the writer can print any double back exactly (see format_shifted).
#include "core/rock/material.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "core/base/data_paths.h"
#include "core/engine/simulation.h"

namespace rockcut {

namespace {

// Powers of ten between the card's units and SI.
constexpr int kMm = -3;   // mm -> m
constexpr int kGpa = 9;   // GPa -> Pa
constexpr int kMpa = 6;   // MPa -> Pa
constexpr int kUnit = 0;  // dimensionless or already SI

// The bounds the study's own numbers stay far inside; beyond them a card is a typo.
constexpr double kMaxStdOverMean = 5.0;
constexpr double kMaxStd = 1000.0e6;  // Pa

[[noreturn]] void fail(const std::string& source, const YAML::Mark& mark, const std::string& key,
                       const std::string& what) {
  // yaml-cpp marks are 0-based; editors and compilers count from 1.
  const int line = mark.line >= 0 ? mark.line + 1 : 1;
  const int col = mark.column >= 0 ? mark.column + 1 : 1;
  throw MaterialError(fmt::format("{}:{}:{}: key '{}': {}", source, line, col, key, what));
}

const char* kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "a scalar";
  }
}

std::string join(const std::vector<std::string>& items, std::string_view sep) {
  std::string out;
  for (const auto& s : items) {
    if (!out.empty()) out += sep;
    out += s;
  }
  return out;
}

// A number as written on the card plus its SI value.
struct Number {
  double si = 0.0;
  std::string text;
  YAML::Mark mark;
};

// Strict decimal grammar: [+-] digits [. digits] [(e|E) [+-] digits]. Rejects what
// yaml-cpp's as<double>() would let through or mangle (.inf, .nan, hex, "1_000").
// On success returns the SI value of the text times 10^exp10.
std::optional<double> parse_decimal(std::string_view s, int exp10, bool* out_of_range) {
  *out_of_range = false;
  std::size_t i = 0;
  bool negative = false;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) negative = s[i++] == '-';
  const std::size_t mantissa_begin = i;
  std::size_t digits = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  }
  if (digits == 0) return std::nullopt;
  const std::string_view mantissa = s.substr(mantissa_begin, i - mantissa_begin);
  long long exponent = 0;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    bool exp_negative = false;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) exp_negative = s[i++] == '-';
    std::size_t exp_digits = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) {
      // Saturate: anything this large is out of range for a double anyway.
      exponent = std::min<long long>(exponent * 10 + (s[i] - '0'), 100000);
      ++i, ++exp_digits;
    }
    if (exp_digits == 0) return std::nullopt;
    if (exp_negative) exponent = -exponent;
  }
  if (i != s.size()) return std::nullopt;
  const std::string canonical =
      fmt::format("{}{}e{}", negative ? "-" : "", mantissa, exponent + exp10);
  double value = 0.0;
  const auto res = std::from_chars(canonical.data(), canonical.data() + canonical.size(), value);
  if (res.ec != std::errc() || res.ptr != canonical.data() + canonical.size() ||
      !std::isfinite(value)) {
    *out_of_range = true;
    return std::nullopt;
  }
  return value;
}

// Prints the shortest decimal that reads back as `x` with the decimal point moved by
// -exp10, i.e. the card text whose parse_decimal(text, exp10) is exactly `x`.
std::string format_shifted(double x, int exp10) {
  if (!std::isfinite(x))
    throw MaterialError(fmt::format("cannot write a non-finite value ({})", x));
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), x, std::chars_format::scientific);
  std::string_view s(buf, static_cast<std::size_t>(res.ptr - buf));  // "-4.3721e+09"
  std::string out;
  if (s.front() == '-') {
    out = "-";
    s.remove_prefix(1);
  }
  const std::size_t e_pos = s.find('e');
  std::string digits(1, s[0]);
  if (e_pos > 1) digits += s.substr(2, e_pos - 2);
  int exponent = 0;
  std::string_view e_text = s.substr(e_pos + 1);
  if (!e_text.empty() && e_text.front() == '+') e_text.remove_prefix(1);
  std::from_chars(e_text.data(), e_text.data() + e_text.size(), exponent);
  if (digits == "0") return out + "0";
  exponent -= exp10;
  // value = d.ddd * 10^exponent; `point` digits stand before the decimal point.
  const int point = exponent + 1;
  const int n = static_cast<int>(digits.size());
  if (point > 7 || point < -4) {
    // Scientific, with a '.' so YAML 1.1 readers (PyYAML) also see a float.
    const std::string rest = n > 1 ? digits.substr(1) : "0";
    return out + fmt::format("{}.{}e{}", digits[0], rest, exponent);
  }
  if (point <= 0) return out + "0." + std::string(static_cast<std::size_t>(-point), '0') + digits;
  if (point >= n) return out + digits + std::string(static_cast<std::size_t>(point - n), '0');
  return out + digits.substr(0, static_cast<std::size_t>(point)) + "." +
         digits.substr(static_cast<std::size_t>(point));
}

// Double-quoted YAML scalar, so names and provenance never turn into numbers or bools.
std::string quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\x{:02x}", u);
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// Plain when unambiguous (a name like vosges-3d), quoted otherwise.
std::string key_text(const std::string& s) {
  const bool plain =
      !s.empty() && std::isalpha(static_cast<unsigned char>(s[0])) &&
      std::all_of(s.begin(), s.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      });
  return plain ? s : quote(s);
}

// One map of the card, checked for unknown and duplicate keys up front, because
// yaml-cpp 0.7 keeps duplicates silently and lookups would return the first one.
class Section {
 public:
  struct Entry {
    std::string key;
    YAML::Mark key_mark;
    YAML::Node value;
  };

  // `where` is what a "missing key" error points at: the line of the section's key.
  Section(const std::string& source, const YAML::Node& node, std::string path, YAML::Mark where,
          std::initializer_list<std::string_view> allowed)
      : source_(source), path_(std::move(path)), where_(where) {
    if (!node.IsMap()) {
      fail(source_, node.Mark().is_null() ? where_ : node.Mark(), path_or_root(),
           fmt::format("must be a map of keys (got {})", kind_of(node)));
    }
    collect(node, allowed, /*any_key=*/false);
  }

  // A free-form map (provenance): any key, still no duplicates.
  Section(const std::string& source, const YAML::Node& node, std::string path, YAML::Mark where)
      : source_(source), path_(std::move(path)), where_(where) {
    if (!node.IsMap()) {
      fail(source_, node.Mark().is_null() ? where_ : node.Mark(), path_or_root(),
           fmt::format("must be a map of keys (got {})", kind_of(node)));
    }
    collect(node, {}, /*any_key=*/true);
  }

  const std::vector<Entry>& entries() const { return entries_; }
  const std::string& source() const { return source_; }

  std::string dotted(std::string_view key) const {
    return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
  }

  const Entry* find(std::string_view key) const {
    for (const auto& e : entries_) {
      if (e.key == key) return &e;
    }
    return nullptr;
  }

  const Entry& require(std::string_view key) const {
    const Entry* e = find(key);
    if (e == nullptr) fail(source_, where_, dotted(key), "missing");
    return *e;
  }

  // Where an error about a value points: the value, or its key when it is empty
  // (yaml-cpp marks an empty value at the next token, often on the next line).
  static YAML::Mark mark_of(const Entry& e) {
    return e.value.IsNull() || e.value.Mark().is_null() ? e.key_mark : e.value.Mark();
  }

  Number number(const Entry& e, int exp10) const {
    const YAML::Mark mark = mark_of(e);
    if (!e.value.IsScalar()) {
      fail(source_, mark, dotted(e.key),
           fmt::format("must be a number (got {})", kind_of(e.value)));
    }
    const std::string& text = e.value.Scalar();
    // A quoted scalar is a string in YAML, whatever it spells.
    if (e.value.Tag() == "!") {
      fail(source_, mark, dotted(e.key),
           fmt::format("must be a number (got the quoted string {})", quote(text)));
    }
    bool out_of_range = false;
    const std::optional<double> v = parse_decimal(text, exp10, &out_of_range);
    if (!v) {
      fail(source_, mark, dotted(e.key),
           out_of_range ? fmt::format("number out of range (got {})", text)
                        : fmt::format("must be a number (got '{}')", text));
    }
    return Number{*v, text, mark};
  }

  Number number(std::string_view key, int exp10) const { return number(require(key), exp10); }

  // Optional key: the struct's default (already SI) when absent.
  Number number_or(std::string_view key, int exp10, double default_si) const {
    const Entry* e = find(key);
    if (e == nullptr) return Number{default_si, format_shifted(default_si, exp10), where_};
    return number(*e, exp10);
  }

  std::string text(const Entry& e) const {
    if (!e.value.IsScalar()) {
      fail(source_, mark_of(e), dotted(e.key),
           fmt::format("must be a string (got {})", kind_of(e.value)));
    }
    return e.value.Scalar();
  }

  Section sub(std::string_view key, std::initializer_list<std::string_view> allowed) const {
    const Entry& e = require(key);
    return Section(source_, e.value, dotted(key), e.key_mark, allowed);
  }

  void check(std::string_view key, const Number& n, bool ok, std::string_view what) const {
    if (!ok) fail(source_, n.mark, dotted(key), fmt::format("{} (got {})", what, n.text));
  }

 private:
  std::string path_or_root() const { return path_.empty() ? "(card)" : path_; }

  void collect(const YAML::Node& node, std::initializer_list<std::string_view> allowed,
               bool any_key) {
    for (const auto& kv : node) {
      const YAML::Node k = kv.first;
      if (!k.IsScalar()) {
        fail(source_, k.Mark(), path_or_root(),
             fmt::format("keys must be plain names (got {})", kind_of(k)));
      }
      const std::string key = k.Scalar();
      if (const Entry* first = find(key)) {
        fail(source_, k.Mark(), dotted(key),
             fmt::format("duplicate key (first given on line {})", first->key_mark.line + 1));
      }
      if (!any_key &&
          std::find(allowed.begin(), allowed.end(), std::string_view(key)) == allowed.end()) {
        std::vector<std::string> names(allowed.begin(), allowed.end());
        fail(source_, k.Mark(), dotted(key),
             fmt::format("unknown key (expected one of: {})", join(names, ", ")));
      }
      entries_.push_back(Entry{key, k.Mark(), kv.second});
    }
  }

  const std::string& source_;
  std::string path_;
  YAML::Mark where_;
  std::vector<Entry> entries_;
};

StrengthDistribution read_strength(const Section& cement, std::string_view key) {
  const Section s = cement.sub(key, {"mean", "std"});
  const Number mean = s.number("mean", kMpa);
  const Number std = s.number("std", kMpa);
  s.check("mean", mean, mean.si > 0.0, "must be > 0");
  s.check("std", std, std.si >= 0.0, "must be >= 0");
  s.check("std", std, std.si <= kMaxStdOverMean * mean.si,
          fmt::format("nonsensical: more than {}x the mean {} MPa", kMaxStdOverMean, mean.text));
  s.check("std", std, std.si <= kMaxStd, "nonsensical: more than 1000 MPa");
  return StrengthDistribution{mean.si, std.si};
}

// The ratio the card must print so that parse gives radius_min * ratio == radius_max
// exactly; rmax / rmin alone can be one ulp off.
double exact_ratio(double rmin, double rmax) {
  const double guess = rmax / rmin;
  double lo = guess;
  double hi = guess;
  if (guess * rmin == rmax) return guess;
  for (int i = 0; i < 16; ++i) {
    hi = std::nextafter(hi, std::numeric_limits<double>::infinity());
    if (hi * rmin == rmax) return hi;
    lo = std::nextafter(lo, -std::numeric_limits<double>::infinity());
    if (lo * rmin == rmax) return lo;
  }
  return guess;  // no double ratio hits rmax exactly: the closest one is written
}

std::vector<std::string> available_cards(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".yaml" && entry.is_regular_file(ec)) {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MaterialError(fmt::format("{}: cannot open material card", path.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

const char* to_string(NegativeDrawRule r) {
  switch (r) {
    case NegativeDrawRule::Resample:
      return "resample";
    case NegativeDrawRule::Clamp:
      return "clamp";
  }
  return "resample";
}

double default_cutter_normal_stiffness(int dim) { return dim == 2 ? 2.0e11 : 1.0e8; }

namespace {

// The card's sections, each read and checked into the material.
void read_grain(const Section& root, Material& m) {
  const Section g = root.sub("grain", {"density_kg_m3", "radius_min_mm", "radius_ratio",
                                       "contact_modulus_gpa", "kn_ks", "friction"});
  const Number density = g.number_or("density_kg_m3", kUnit, m.density);
  g.check("density_kg_m3", density, density.si > 0.0, "must be > 0");
  const Number rmin = g.number("radius_min_mm", kMm);
  g.check("radius_min_mm", rmin, rmin.si > 0.0, "must be > 0");
  const Number ratio = g.number("radius_ratio", kUnit);
  g.check("radius_ratio", ratio, ratio.si >= 1.0, "must be >= 1 (it is R_max / R_min)");
  const Number ec = g.number("contact_modulus_gpa", kGpa);
  g.check("contact_modulus_gpa", ec, ec.si > 0.0, "must be > 0");
  const Number knks = g.number("kn_ks", kUnit);
  g.check("kn_ks", knks, knks.si > 0.0, "must be > 0");
  const Number mu = g.number("friction", kUnit);
  g.check("friction", mu, mu.si >= 0.0, "must be >= 0");
  m.density = density.si;
  m.radius_min = rmin.si;
  m.radius_max = rmin.si * ratio.si;
  m.contact_modulus = ec.si;
  m.contact_kn_ks = knks.si;
  m.friction = mu.si;
}

void read_cement(const Section& root, const std::string& source, Material& m) {
  const Section c =
      root.sub("cement", {"radius_multiplier", "modulus_gpa", "kn_ks", "tensile_strength_mpa",
                          "shear_strength_mpa", "negative_draw"});
  const Number lambda = c.number("radius_multiplier", kUnit);
  c.check("radius_multiplier", lambda, lambda.si > 0.0 && lambda.si <= 2.0, "must be in (0, 2]");
  const Number eb = c.number("modulus_gpa", kGpa);
  c.check("modulus_gpa", eb, eb.si > 0.0, "must be > 0");
  const Number knks = c.number("kn_ks", kUnit);
  c.check("kn_ks", knks, knks.si > 0.0, "must be > 0");
  m.bond_radius_multiplier = lambda.si;
  m.bond_modulus = eb.si;
  m.bond_kn_ks = knks.si;
  m.bond_tensile = read_strength(c, "tensile_strength_mpa");
  m.bond_shear = read_strength(c, "shear_strength_mpa");
  const Section::Entry& draw = c.require("negative_draw");
  const std::string rule = c.text(draw);
  if (rule == "resample") {
    m.negative_draw = NegativeDrawRule::Resample;
  } else if (rule == "clamp") {
    m.negative_draw = NegativeDrawRule::Clamp;
  } else {
    fail(source, Section::mark_of(draw), c.dotted("negative_draw"),
         fmt::format("must be resample or clamp (got '{}')", rule));
  }
}

void read_packing(const Section& root, Material& m) {
  const Section p =
      root.sub("packing", {"porosity", "bond_gap_tolerance_mm", "seating_stress_mpa"});
  const Number porosity = p.number("porosity", kUnit);
  p.check("porosity", porosity, porosity.si > 0.0 && porosity.si < 1.0, "must be in (0, 1)");
  const Number gap = p.number_or("bond_gap_tolerance_mm", kMm, m.bond_gap_tolerance);
  p.check("bond_gap_tolerance_mm", gap, gap.si >= 0.0, "must be >= 0");
  const Number seat = p.number_or("seating_stress_mpa", kMpa, m.seating_stress);
  p.check("seating_stress_mpa", seat, seat.si > 0.0, "must be > 0");
  m.porosity = porosity.si;
  m.bond_gap_tolerance = gap.si;
  m.seating_stress = seat.si;
}

void read_damping(const Section& root, Material& m) {
  if (root.find("damping") != nullptr) {
    const Section d = root.sub("damping", {"local", "cutting"});
    const Number alpha = d.number_or("local", kUnit, m.local_damping);
    d.check("local", alpha, alpha.si >= 0.0 && alpha.si < 1.0, "must be in [0, 1)");
    m.local_damping = alpha.si;
    if (d.find("cutting") != nullptr) {
      const Number cut = d.number("cutting", kUnit);
      d.check("cutting", cut, cut.si >= 0.0 && cut.si < 1.0, "must be in [0, 1)");
      m.cutting_damping = cut.si;
    }
  }
}

void read_cutter_contact(const Section& root, Material& m) {
  if (root.find("cutter_contact") != nullptr) {
    const Section w = root.sub("cutter_contact",
                               {"normal_stiffness_n_per_m", "kn_ks", "friction", "pile_edge_mm"});
    const Number kn = w.number_or("normal_stiffness_n_per_m", kUnit, m.cutter_normal_stiffness);
    w.check("normal_stiffness_n_per_m", kn, kn.si > 0.0, "must be > 0");
    const Number knks = w.number_or("kn_ks", kUnit, m.cutter_kn_ks);
    w.check("kn_ks", knks, knks.si > 0.0, "must be > 0");
    const Number mu = w.number_or("friction", kUnit, m.cutter_friction);
    w.check("friction", mu, mu.si >= 0.0, "must be >= 0");
    const Number edge = w.number_or("pile_edge_mm", kMm, m.pile_edge);
    w.check("pile_edge_mm", edge, edge.si >= 0.0, "must be >= 0 (above the surface)");
    m.pile_edge = edge.si;
    m.cutter_normal_stiffness = kn.si;
    m.cutter_kn_ks = knks.si;
    m.cutter_friction = mu.si;
  }
}

void read_provenance(const Section& root, const std::string& source, Material& m) {
  if (const Section::Entry* prov = root.find("provenance")) {
    const Section p(source, prov->value, "provenance", prov->key_mark);
    for (const auto& e : p.entries()) {
      if (e.value.IsNull()) {
        m.provenance[e.key] = "";
      } else {
        m.provenance[e.key] = p.text(e);
      }
    }
  }
}

// The card's one YAML document; a syntax error names the file, line and column.
YAML::Node single_document(const std::string& yaml_text, const std::string& source) {
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(yaml_text);
  } catch (const YAML::Exception& e) {
    // e.what() repeats the mark in yaml-cpp's own format; keep only the message.
    const int line = e.mark.line >= 0 ? e.mark.line + 1 : 1;
    const int col = e.mark.column >= 0 ? e.mark.column + 1 : 1;
    throw MaterialError(fmt::format("{}:{}:{}: YAML syntax error: {}", source, line, col, e.msg));
  }
  if (docs.empty() || docs[0].IsNull()) {
    throw MaterialError(fmt::format("{}:1:1: empty material card", source));
  }
  if (docs.size() > 1) {
    throw MaterialError(fmt::format("{}:1:1: a material card holds one YAML document (got {})",
                                    source, docs.size()));
  }
  return docs[0];
}

}  // namespace

Material parse_material(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root_node = single_document(yaml_text, source);

  try {
    const Section root(
        source, root_node, "", root_node.Mark(),
        {"name", "dim", "grain", "cement", "packing", "damping", "cutter_contact", "provenance"});
    Material m;

    const Section::Entry& name = root.require("name");
    m.name = root.text(name);
    if (m.name.empty()) fail(source, Section::mark_of(name), "name", "must not be empty");

    const Number dim = root.number("dim", kUnit);
    root.check("dim", dim, dim.si == 2.0 || dim.si == 3.0, "must be 2 or 3");
    m.dim = static_cast<int>(dim.si);
    m.cutter_normal_stiffness = default_cutter_normal_stiffness(m.dim);

    read_grain(root, m);
    read_cement(root, source, m);
    read_packing(root, m);
    read_damping(root, m);
    read_cutter_contact(root, m);
    read_provenance(root, source, m);
    return m;
  } catch (const YAML::Exception& e) {
    // Should not happen after the checks above; still name the file.
    throw MaterialError(
        fmt::format("{}:{}:{}: {}", source, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
}

Material load_material(const std::string& name_or_path, const std::string& materials_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!name_or_path.empty() && fs::is_regular_file(name_or_path, ec)) {
    return parse_material(read_file(name_or_path), name_or_path);
  }
  std::string dir = materials_dir;
  if (dir.empty()) {
    const char* env = std::getenv("ROCKCUT_MATERIALS_DIR");
    dir = (env != nullptr && *env != '\0') ? env : data_dir() + "/materials";
  }
  // Accept "vosges-3d" and "vosges-3d.yaml" alike.
  std::string stem = name_or_path;
  if (stem.size() > 5 && stem.ends_with(".yaml")) stem.resize(stem.size() - 5);
  const fs::path card = fs::path(dir) / (stem + ".yaml");
  if (!stem.empty() && fs::is_regular_file(card, ec)) {
    return parse_material(read_file(card), card.string());
  }
  const std::vector<std::string> names = available_cards(dir);
  throw MaterialError(fmt::format(
      "material '{}' not found: not a file, and no {}.yaml in {} (available: {})", name_or_path,
      stem, dir, names.empty() ? std::string("none") : join(names, ", ")));
}

std::string material_to_yaml(const Material& m) {
  const auto num = [](double si, int exp10) { return format_shifted(si, exp10); };
  std::string y;
  y += "# rockcut material card (engineering units: mm, GPa, MPa; see core/rock/material.h)\n";
  y += fmt::format("name: {}\n", key_text(m.name));
  y += fmt::format("dim: {}\n", m.dim);
  y += "grain:\n";
  y += fmt::format("  density_kg_m3: {}\n", num(m.density, kUnit));
  y += fmt::format("  radius_min_mm: {}\n", num(m.radius_min, kMm));
  y += fmt::format("  radius_ratio: {}\n", num(exact_ratio(m.radius_min, m.radius_max), kUnit));
  y += fmt::format("  contact_modulus_gpa: {}\n", num(m.contact_modulus, kGpa));
  y += fmt::format("  kn_ks: {}\n", num(m.contact_kn_ks, kUnit));
  y += fmt::format("  friction: {}\n", num(m.friction, kUnit));
  y += "cement:\n";
  y += fmt::format("  radius_multiplier: {}\n", num(m.bond_radius_multiplier, kUnit));
  y += fmt::format("  modulus_gpa: {}\n", num(m.bond_modulus, kGpa));
  y += fmt::format("  kn_ks: {}\n", num(m.bond_kn_ks, kUnit));
  y += fmt::format("  tensile_strength_mpa: {{mean: {}, std: {}}}\n",
                   num(m.bond_tensile.mean, kMpa), num(m.bond_tensile.std, kMpa));
  y += fmt::format("  shear_strength_mpa: {{mean: {}, std: {}}}\n", num(m.bond_shear.mean, kMpa),
                   num(m.bond_shear.std, kMpa));
  y += fmt::format("  negative_draw: {}\n", to_string(m.negative_draw));
  y += "packing:\n";
  y += fmt::format("  porosity: {}\n", num(m.porosity, kUnit));
  y += fmt::format("  bond_gap_tolerance_mm: {}\n", num(m.bond_gap_tolerance, kMm));
  if (m.seating_stress != kDefaultSeatingStress)
    y += fmt::format("  seating_stress_mpa: {}\n", num(m.seating_stress, kMpa));
  y += "damping:\n";
  y += fmt::format("  local: {}\n", num(m.local_damping, kUnit));
  if (m.cutting_damping >= 0.0) y += fmt::format("  cutting: {}\n", num(m.cutting_damping, kUnit));
  y += "cutter_contact:\n";
  y += fmt::format("  normal_stiffness_n_per_m: {}\n", num(m.cutter_normal_stiffness, kUnit));
  y += fmt::format("  kn_ks: {}\n", num(m.cutter_kn_ks, kUnit));
  y += fmt::format("  friction: {}\n", num(m.cutter_friction, kUnit));
  if (m.pile_edge > 0.0) y += fmt::format("  pile_edge_mm: {}\n", num(m.pile_edge, kMm));
  if (!m.provenance.empty()) {
    y += "provenance:\n";
    for (const auto& [key, value] : m.provenance) {
      y += fmt::format("  {}: {}\n", key_text(key), quote(value));
    }
  }
  return y;
}

std::string material_fingerprint(const Material& m) {
  // SI values, shortest round-trip text: equal fingerprints <=> equal physics.
  return fmt::format(
             "material/v1 dim={} density={} radius_min={} radius_max={} contact_modulus={} "
             "contact_kn_ks={} friction={} bond_radius_multiplier={} bond_modulus={} bond_kn_ks={} "
             "bond_tensile={}+-{} bond_shear={}+-{} negative_draw={} porosity={} "
             "bond_gap_tolerance={} local_damping={} cutter_normal_stiffness={} cutter_kn_ks={} "
             "cutter_friction={}",
             m.dim, m.density, m.radius_min, m.radius_max, m.contact_modulus, m.contact_kn_ks,
             m.friction, m.bond_radius_multiplier, m.bond_modulus, m.bond_kn_ks,
             m.bond_tensile.mean, m.bond_tensile.std, m.bond_shear.mean, m.bond_shear.std,
             to_string(m.negative_draw), m.porosity, m.bond_gap_tolerance, m.local_damping,
             m.cutter_normal_stiffness, m.cutter_kn_ks, m.cutter_friction) +
         // Only when set, so that the cards without it keep their job identities.
         (m.cutting_damping >= 0.0 ? fmt::format(" cutting_damping={}", m.cutting_damping) : "") +
         (m.seating_stress != kDefaultSeatingStress
              ? fmt::format(" seating_stress={}", m.seating_stress)
              : "") +
         (m.pile_edge > 0.0 ? fmt::format(" pile_edge={}", m.pile_edge) : "");
}

SimulationParams simulation_params(const Material& m) {
  SimulationParams p;
  p.density = m.density;
  p.contact_modulus = m.contact_modulus;
  p.contact_kn_ks = m.contact_kn_ks;
  p.friction = m.friction;
  p.bond_modulus = m.bond_modulus;
  p.bond_kn_ks = m.bond_kn_ks;
  p.local_damping = m.local_damping;
  return p;
}

}  // namespace rockcut
