// Writing files so that a reader (or a process killed half-way) never sees a partial
// one: write to a unique temporary name beside the target, then rename() it in place.
#pragma once

#include <H5Epublic.h>

#include <string>

namespace rockcut {

// `path` + ".tmp.<pid>.<n>": the pid keeps processes apart, the counter threads.
std::string unique_temp_path(const std::string& path);

// Renames `tmp` onto `path`; on failure removes `tmp` and throws naming both and `who`.
void publish_file(const std::string& tmp, const std::string& path, const char* who);

void remove_quietly(const std::string& path);

// `text` into `path` through a unique temporary and a rename, so that nobody ever reads
// half of it; `executable` adds the execute bits (scripts). Throws naming the file and `who`.
void write_text_file(const std::string& path, const std::string& text, const char* who,
                     bool executable = false);

// The whole file; throws naming it when it cannot be read.
std::string read_text_file(const std::string& path);

// HDF5 prints its error stack to stderr by default; rockcut reports through
// exceptions instead. The setting is per thread in this thread-safe HDF5 build.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

}  // namespace rockcut
