#include "campaign/yaml_json.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <regex>
#include <sstream>

namespace rockcut {

namespace {

SourcePosition position_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return {};
  return {m.line + 1, m.column + 1};
}

nlohmann::ordered_json typed_scalar(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (n.Tag() == "!") return s;  // quoted: a string whatever it looks like
  static const std::regex null_re("~|null|Null|NULL|");
  static const std::regex true_re("true|True|TRUE");
  static const std::regex false_re("false|False|FALSE");
  static const std::regex int_re("[-+]?[0-9]+");
  static const std::regex float_re(
      "[-+]?(\\.[0-9]+|[0-9]+(\\.[0-9]*)?)([eE][-+]?[0-9]+)?|[-+]?\\.(inf|Inf|INF)|\\.(nan|NaN|"
      "NAN)");
  if (std::regex_match(s, null_re)) return nullptr;
  if (std::regex_match(s, true_re)) return true;
  if (std::regex_match(s, false_re)) return false;
  if (std::regex_match(s, int_re)) {
    long long v = 0;
    const char* b = s.data() + (s[0] == '+' ? 1 : 0);
    const auto r = std::from_chars(b, s.data() + s.size(), v);
    if (r.ec == std::errc()) return v;
  }
  if (std::regex_match(s, float_re)) return std::stod(s);
  return s;
}

struct Converter {
  YamlDocument& doc;

  nlohmann::ordered_json convert(const YAML::Node& n, const std::string& ptr) {
    doc.positions[ptr] = position_of(n);
    switch (n.Type()) {
      case YAML::NodeType::Null:
        return nullptr;
      case YAML::NodeType::Scalar:
        return typed_scalar(n);
      case YAML::NodeType::Sequence: {
        nlohmann::ordered_json a = nlohmann::ordered_json::array();
        for (std::size_t i = 0; i < n.size(); ++i)
          a.push_back(convert(n[i], fmt::format("{}/{}", ptr, i)));
        return a;
      }
      case YAML::NodeType::Map: {
        nlohmann::ordered_json o = nlohmann::ordered_json::object();
        for (const auto& kv : n) {
          if (!kv.first.IsScalar())
            throw InputError(fmt::format("{}:{}:{}: keys must be plain names", doc.file,
                                         position_of(kv.first).line, position_of(kv.first).column));
          const std::string key = kv.first.Scalar();
          const std::string child = ptr + "/" + pointer_token(key);
          if (o.contains(key)) {
            // yaml-cpp accepts a repeated key silently and keeps the first.
            const SourcePosition again = position_of(kv.first);
            throw InputError(fmt::format("{}:{}:{}: key '{}' is given twice (first at {})",
                                         doc.file, again.line, again.column, key,
                                         doc.where(child + "#key")));
          }
          doc.positions[child + "#key"] = position_of(kv.first);
          o[key] = convert(kv.second, child);
        }
        return o;
      }
      case YAML::NodeType::Undefined:
        break;
    }
    return nullptr;
  }
};

}  // namespace

// "/factors/doc_mm/1" -> "factors.doc_mm[1]"
std::string key_path(const std::string& pointer) {
  std::string out;
  std::size_t i = 1;
  while (i <= pointer.size() && !pointer.empty()) {
    const std::size_t j = std::min(pointer.find('/', i), pointer.size());
    const std::string tok = pointer.substr(i, j - i);
    const bool index = !tok.empty() && std::all_of(tok.begin(), tok.end(), ::isdigit);
    out += index ? "[" + tok + "]" : (out.empty() ? "" : ".") + tok;
    i = j + 1;
  }
  return out.empty() ? "(top level)" : out;
}

std::string pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string YamlDocument::where(const std::string& pointer) const {
  std::string p = pointer;
  for (;;) {
    const auto it = positions.find(p);
    if (it != positions.end() && it->second.line > 0)
      return fmt::format("{}:{}:{}", file, it->second.line, it->second.column);
    if (p.empty()) return file;
    const auto hash = p.rfind('#');
    const auto slash = p.rfind('/');
    if (hash != std::string::npos && (slash == std::string::npos || hash > slash))
      p.erase(hash);
    else if (slash != std::string::npos)
      p.erase(slash);
    else
      p.clear();
  }
}

YamlDocument parse_yaml_document(const std::string& text, const std::string& file) {
  YamlDocument doc;
  doc.file = file;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}:{}: YAML syntax error: {}", file, e.mark.line + 1,
                                 e.mark.column + 1, e.msg));
  }
  Converter c{doc};
  doc.json = c.convert(root, "");
  return doc;
}

YamlDocument load_yaml_document(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_yaml_document(ss.str(), path);
}

}  // namespace rockcut
