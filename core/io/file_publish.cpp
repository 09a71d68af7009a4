#include "core/io/file_publish.h"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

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

void write_text_file(const std::string& path, const std::string& text, const char* who,
                     bool executable) {
  const std::string tmp = unique_temp_path(path);
  {
    std::ofstream out(tmp, std::ios::trunc | std::ios::binary);
    out << text;
    out.flush();
    if (!out) {
      remove_quietly(tmp);
      throw std::runtime_error(fmt::format("{}: cannot write '{}'", who, path));
    }
  }
  if (executable) {
    namespace fs = std::filesystem;
    fs::permissions(tmp, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add);
  }
  publish_file(tmp, path, who);
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace rockcut
