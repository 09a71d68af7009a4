// The binary names the commit it was built from, also after a rebuild without a new
// CMake configure (the stamp is written at build time).
#include <gtest/gtest.h>

#include <string>

#include "campaign/slurm.h"
#include "core/base/version.h"

namespace rockcut {
namespace {

TEST(Version, TheBinaryNamesTheCommitItWasBuiltFrom) {
  const CommandResult r =
      run_command({"git", "-C", ROCKCUT_SOURCE_DIR, "rev-parse", "--short=12", "HEAD"});
  std::string head = r.status == 0 ? r.out : "";
  while (!head.empty() && (head.back() == '\n' || head.back() == '\r')) head.pop_back();
  if (head.empty()) GTEST_SKIP() << "not a git checkout";
  const std::string built = git_commit();
  EXPECT_EQ(built.substr(0, head.size()), head) << "built from " << built << ", HEAD is " << head;
  EXPECT_TRUE(built.size() == head.size() || built == head + "-dirty") << built;
}

}  // namespace
}  // namespace rockcut
