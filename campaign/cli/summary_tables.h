// What rockcut summary and rockcut report share: the laboratory series drawn beside an
// envelope, and the rows of a summary a person reads first.
#pragma once

#include <fmt/format.h>

#include <filesystem>
#include <string>

#include "campaign/analysis/summary.h"
#include "campaign/cli/commands.h"
#include "core/base/data_paths.h"

namespace rockcut::cli {

// The laboratory triaxial series of Vosges sandstone shipped with the calibration target.
inline std::string default_lab_data() {
  return data_dir() + "/materials/targets/lab-vosges-polyaxial.csv";
}

// --lab-data: a file, or 'none'.
inline std::string lab_data_of(const std::string& arg) {
  if (arg == "none") return "";
  if (!std::filesystem::exists(arg))
    throw UsageError(fmt::format("--lab-data {}: no such file", arg));
  return arg;
}

// The rows a person reads first: the groups, segments or table of a summary.
inline const Records& main_table(const Records& s) {
  for (const char* k : {"groups", "segments", "table"})
    if (s.contains(k)) return s.at(k);
  return s;
}

}  // namespace rockcut::cli
