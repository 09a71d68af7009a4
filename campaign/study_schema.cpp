// Validation of a study document against schemas/study.schema.json (valijson,
// through its nlohmann-json adapter), with each error mapped back to its YAML position.
// Alone in its file: GCC 12 raises a false -Wrestrict inside valijson's json_pointer.
#include <fmt/format.h>

#include <algorithm>
#include <regex>
#include <set>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "campaign/schemas.h"
#include "campaign/study.h"

namespace rockcut {

namespace {

const valijson::Schema& study_schema() {
  static const valijson::Schema* schema = [] {
    auto* s = new valijson::Schema();  // built once, never torn down (used to the end)
    const nlohmann::json j = nlohmann::json::parse(kStudySchema);
    valijson::SchemaParser parser;  // draft 7
    valijson::adapters::NlohmannJsonAdapter a(j);
    parser.populateSchema(a, *s);
    return s;
  }();
  return *schema;
}

bool is_wrapper(const std::string& d) { return d.rfind("Failed to validate", 0) == 0; }

}  // namespace

std::vector<std::string> schema_errors(const YamlDocument& doc) {
  const nlohmann::json j = nlohmann::json::parse(doc.json.dump());
  valijson::Validator v;  // one per call: its regex cache is not thread-safe
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter a(j);
  std::vector<std::string> out;
  if (v.validate(study_schema(), a, &results)) return out;
  std::vector<std::pair<std::string, std::string>> all;
  valijson::ValidationResults::Error e;
  while (results.popError(e)) {
    std::string ptr;
    for (std::size_t i = 1; i < e.context.size(); ++i) {
      std::string t = e.context[i];
      if (t.size() >= 2 && t.front() == '[' && t.back() == ']') t = t.substr(1, t.size() - 2);
      ptr.push_back('/');
      ptr.append(pointer_token(t));
    }
    all.emplace_back(ptr, e.description);
  }
  const bool only_wrappers =
      std::all_of(all.begin(), all.end(), [](const auto& e) { return is_wrapper(e.second); });
  std::set<std::string> said;
  for (const auto& [ptr0, d] : all) {
    if (is_wrapper(d) && !only_wrappers) continue;
    std::string ptr = ptr0;
    // required / additionalProperties point at the parent; the key is in the text.
    static const std::regex quoted("'([^']+)'\\.?$");
    std::smatch m;
    if (d.find("could not be validated") != std::string::npos && std::regex_search(d, m, quoted))
      ptr += "/" + pointer_token(m[1].str());
    const bool unknown_key = d.find("could not be validated") != std::string::npos;
    std::string why = unknown_key ? "unknown key" : d;
    if (d.rfind("Failed to match against any enum values", 0) == 0)
      why = "not one of the allowed values";
    // An unknown key is pointed at itself, anything else at its value.
    const bool keyed = unknown_key && doc.positions.count(ptr + "#key") > 0;
    const std::string line =
        fmt::format("{}: {}: {}", doc.where(keyed ? ptr + "#key" : ptr), key_path(ptr), why);
    if (said.insert(line).second) out.push_back(line);
  }
  return out;
}

}  // namespace rockcut
