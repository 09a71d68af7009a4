#include "core/base/data_paths.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#ifndef ROCKCUT_SOURCE_DIR
#define ROCKCUT_SOURCE_DIR "."
#endif

namespace rockcut {

namespace {

std::string env_or_empty(const char* name) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? std::string(v) : std::string();
}

}  // namespace

std::string data_dir() {
  namespace fs = std::filesystem;
  if (std::string env = env_or_empty("ROCKCUT_DATA_DIR"); !env.empty()) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path share = exe.parent_path().parent_path() / "share" / "rockcut";
    if (fs::is_directory(share / "materials", ec)) return share.string();
  }
  return ROCKCUT_SOURCE_DIR;
}

std::string results_dir() {
  namespace fs = std::filesystem;
  if (std::string env = env_or_empty("ROCKCUT_RESULTS_DIR"); !env.empty()) return env;
  return (fs::current_path() / "results").string();
}

}  // namespace rockcut
