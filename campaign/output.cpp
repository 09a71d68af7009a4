#include "campaign/output.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace rockcut {

OutputFormat parse_format(const std::string& s) {
  if (s == "table") return OutputFormat::Table;
  if (s == "json") return OutputFormat::Json;
  if (s == "csv") return OutputFormat::Csv;
  throw std::invalid_argument("--format must be table, json or csv, not '" + s + "'");
}

namespace {

std::string cell(const nlohmann::ordered_json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
  return v.dump();
}

std::string csv_cell(const nlohmann::ordered_json& v) {
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n") != std::string::npos) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }
  return s;
}

}  // namespace

std::string format_records(const nlohmann::ordered_json& j, OutputFormat f) {
  std::string out;
  if (f == OutputFormat::Json) {
    return j.dump(2) + "\n";
  }
  const nlohmann::ordered_json rows = j.is_array() ? j : nlohmann::ordered_json::array({j});
  std::vector<std::string> keys;
  for (const auto& r : rows)
    for (const auto& [k, v] : r.items())
      if (!v.is_object() && std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  if (f == OutputFormat::Csv) {
    std::string header;
    for (const auto& k : keys) {
      if (!header.empty()) header += ',';
      header += k;
    }
    out += header + "\n";
    for (const auto& r : rows) {
      std::string line;
      for (std::size_t c = 0; c < keys.size(); ++c) {
        if (c) line += ',';
        if (r.contains(keys[c])) line += csv_cell(r[keys[c]]);
      }
      out += line + "\n";
    }
    return out;
  }
  if (rows.size() == 1) {
    std::size_t w = 0;
    for (const auto& k : keys) w = std::max(w, k.size());
    for (const auto& [k, v] : rows[0].items()) {
      if (v.is_object()) {
        for (const auto& [k2, v2] : v.items())
          out += fmt::format("{:<{}}  {}\n", k + "." + k2, w, cell(v2));
      } else {
        out += fmt::format("{:<{}}  {}\n", k, w, cell(v));
      }
    }
    return out;
  }
  std::vector<std::size_t> width(keys.size());
  for (std::size_t c = 0; c < keys.size(); ++c) {
    width[c] = keys[c].size();
    for (const auto& r : rows)
      if (r.contains(keys[c])) width[c] = std::max(width[c], cell(r[keys[c]]).size());
  }
  std::string line;
  for (std::size_t c = 0; c < keys.size(); ++c) line += fmt::format("{:<{}}  ", keys[c], width[c]);
  out += line + "\n";
  for (const auto& r : rows) {
    line.clear();
    for (std::size_t c = 0; c < keys.size(); ++c)
      line += fmt::format("{:<{}}  ", r.contains(keys[c]) ? cell(r[keys[c]]) : "", width[c]);
    out += line + "\n";
  }
  return out;
}

void print_records(const nlohmann::ordered_json& j, OutputFormat f) {
  fmt::print("{}", format_records(j, f));
}

}  // namespace rockcut
