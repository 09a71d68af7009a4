// How commands report numbers: a human table by default, JSON or CSV for scripts.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace rockcut {

enum class OutputFormat { Table, Json, Csv };

OutputFormat parse_format(const std::string& s);

// One record (a JSON object) or a list of records (a JSON array of objects).
void print_records(const nlohmann::ordered_json& j, OutputFormat f);
std::string format_records(const nlohmann::ordered_json& j, OutputFormat f);

}  // namespace rockcut
