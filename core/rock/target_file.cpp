#include "core/rock/target_file.h"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

#include "core/base/data_paths.h"

namespace rockcut {

std::string target_file(const std::string& name_or_path) {
  if (std::filesystem::exists(name_or_path)) return name_or_path;
  return data_dir() + "/materials/targets/" + name_or_path + ".yaml";
}

YAML::Node load_target_yaml(const std::string& name_or_path, const std::string& what,
                            std::string& path) {
  path = target_file(name_or_path);
  if (!std::filesystem::exists(path))
    throw std::runtime_error(
        fmt::format("{} '{}' not found (neither a file nor materials/targets/{}.yaml)", what,
                    name_or_path, name_or_path));
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(fmt::format("{}: {}", path, e.what()));
  }
}

}  // namespace rockcut
