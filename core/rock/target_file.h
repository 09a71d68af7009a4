// Calibration targets (materials/targets/*.yaml): how a name on the command line finds
// its file, shared by the lab calibration and the cutter calibration.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace rockcut {

// A file when one exists at `name_or_path`, else materials/targets/<name>.yaml in the
// source tree (which may not exist either).
std::string target_file(const std::string& name_or_path);

// The target's YAML and the file it came from. Throws naming `what` ("calibration
// target", "cutting target") when there is no such file, and the file on a parse error.
YAML::Node load_target_yaml(const std::string& name_or_path, const std::string& what,
                            std::string& path);

}  // namespace rockcut
