#include "core/file_publish.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

namespace rockcut {

std::string unique_temp_path(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return fmt::format("{}.tmp.{}.{}", path, ::getpid(), counter.fetch_add(1));
}

void remove_quietly(const std::string& path) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
}

void publish_file(const std::string& tmp, const std::string& path, const char* who) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    remove_quietly(tmp);
    throw std::runtime_error(
        fmt::format("{}: cannot rename '{}' to '{}': {}", who, tmp, path, ec.message()));
  }
}

}  // namespace rockcut
