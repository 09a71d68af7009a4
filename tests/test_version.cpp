// The binary names the commit it was built from, also after a rebuild without a new
// CMake configure (the stamp is written at build time).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "core/version.h"

namespace rockcut {
namespace {

std::string head_commit() {
  const std::string cmd =
      std::string("git -C '") + ROCKCUT_SOURCE_DIR + "' rev-parse --short=12 HEAD 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return "";
  char buf[64] = {};
  const bool got = std::fgets(buf, sizeof buf, p) != nullptr;
  pclose(p);
  std::string s = got ? buf : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

TEST(Version, TheBinaryNamesTheCommitItWasBuiltFrom) {
  const std::string head = head_commit();
  if (head.empty()) GTEST_SKIP() << "not a git checkout";
  const std::string built = git_commit();
  EXPECT_EQ(built.substr(0, head.size()), head) << "built from " << built << ", HEAD is " << head;
  EXPECT_TRUE(built.size() == head.size() || built == head + "-dirty") << built;
}

}  // namespace
}  // namespace rockcut
