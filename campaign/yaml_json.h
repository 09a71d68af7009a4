// YAML documents as typed JSON, with the position of every node, so a study can be
// validated by a JSON-Schema validator and each error pointed at its line and column.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace rockcut {

// A bad input file: the message starts with file:line:col.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SourcePosition {
  int line = 0, column = 0;  // 1-based; 0 = unknown
};

struct YamlDocument {
  std::string file;
  nlohmann::ordered_json json;
  // JSON pointer ("/factors/doc_mm/1") -> where the node starts; keys too ("/factors/doc_mm#key").
  std::map<std::string, SourcePosition> positions;

  // "file:line:col" of the node at `pointer`, or of its nearest known ancestor.
  std::string where(const std::string& pointer) const;
};

// Plain scalars become null, bool, integer or float when they read fully as one
// (YAML 1.2 core schema); quoted ones stay strings. Duplicate keys are refused.
YamlDocument load_yaml_document(const std::string& path);
YamlDocument parse_yaml_document(const std::string& text, const std::string& file);

// JSON pointer escaping of one path token (RFC 6901).
std::string pointer_token(const std::string& key);
// "/factors/doc_mm/1" -> "factors.doc_mm[1]", how error messages name a key.
std::string key_path(const std::string& pointer);

}  // namespace rockcut
