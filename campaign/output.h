// How commands report numbers: a human table by default, JSON or CSV for scripts.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

namespace rockcut {

enum class OutputFormat { Table, Json, Csv };

OutputFormat parse_format(const std::string& s);

// A number for a record: JSON has no NaN or infinity, so those become null.
inline nlohmann::ordered_json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
}

// One record (a JSON object) or a list of records (a JSON array of objects).
void print_records(const nlohmann::ordered_json& j, OutputFormat f);
std::string format_records(const nlohmann::ordered_json& j, OutputFormat f);

}  // namespace rockcut
