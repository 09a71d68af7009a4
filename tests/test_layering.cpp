// The rooms of the source tree and their order (docs/architecture.md): a file may include
// headers of its own room and of rooms below it, never of a room above or beside it. The
// CMake libraries follow the same order; this check reads the #include lines, so it also
// catches a wrong-way include that the shared include path would let compile.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "support.h"

namespace {

namespace fs = std::filesystem;

struct Room {
  std::string dir;  // relative to the source root
  int level;        // a room may include rooms of lower level
};

// Rooms on one level (lab and cutting) are siblings: neither includes the other.
const std::vector<Room>& rooms() {
  static const std::vector<Room> r = {
      {"core/base", 0}, {"core/engine", 1},       {"core/io", 2},
      {"core/rock", 3}, {"core/lab", 4},          {"core/cutting", 4},
      {"campaign", 5},  {"campaign/analysis", 6}, {"campaign/cli", 7},
  };
  return r;
}

// The room a file or header path belongs to: the longest room folder that holds it.
const Room* room_of(const std::string& path) {
  const Room* best = nullptr;
  for (const Room& r : rooms())
    if (path.rfind(r.dir + "/", 0) == 0 && (!best || r.dir.size() > best->dir.size())) best = &r;
  return best;
}

std::vector<std::string> layering_violations(const fs::path& root) {
  std::vector<std::string> out;
  static const std::regex include(R"(^\s*#\s*include\s*"((core|campaign)/[^"]+)\")");
  for (const char* top : {"core", "campaign"}) {
    if (!fs::exists(root / top)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      if (!entry.is_regular_file()) continue;
      const std::string ext = entry.path().extension().string();
      if (ext != ".h" && ext != ".cpp" && ext != ".in") continue;
      const std::string rel = fs::relative(entry.path(), root).generic_string();
      const Room* from = room_of(rel);
      if (!from) {
        out.push_back(rel + ": not in a room");
        continue;
      }
      std::ifstream in(entry.path());
      std::string line;
      int lineno = 0;
      while (std::getline(in, line)) {
        ++lineno;
        std::smatch m;
        if (!std::regex_search(line, m, include)) continue;
        const std::string header = m[1];
        const Room* to = room_of(header);
        const std::string where = rel + ":" + std::to_string(lineno) + ": includes " + header;
        if (!to)
          out.push_back(where + ", which is in no room");
        else if (to != from && to->level >= from->level)
          out.push_back(where + " (" + to->dir + " is not below " + from->dir + ")");
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

}  // namespace

class Layering : public rockcut::testing_support::ScratchDirTest {};

TEST_F(Layering, EveryIncludeOfTheTreeRunsDownTheRooms) {
  const std::vector<std::string> v = layering_violations(ROCKCUT_SOURCE_DIR);
  std::string all;
  for (const std::string& s : v) all += s + "\n";
  EXPECT_TRUE(v.empty()) << all;
}

TEST_F(Layering, AWrongWayIncludeIsNamedWithItsFileAndLine) {
  const fs::path root = dir_;
  write(root / "core/engine/simulation.h", "#pragma once\n#include \"core/engine/vec.h\"\n");
  // The engine reaching up into the cutting test, a lab test into its sibling, a loose file.
  write(root / "core/engine/walls.cpp",
        "#include \"core/engine/simulation.h\"\n\n#include \"core/cutting/cutter.h\"\n");
  write(root / "core/lab/lab.cpp",
        "#include \"core/rock/material.h\"\n#include \"core/cutting/cutting.h\"\n");
  write(root / "core/stray.h", "#pragma once\n");
  write(root / "campaign/analysis/summary.cpp", "#include \"campaign/store.h\"\n");
  const std::vector<std::string> v = layering_violations(root);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0],
            "core/engine/walls.cpp:3: includes core/cutting/cutter.h (core/cutting is not below "
            "core/engine)");
  EXPECT_EQ(v[1],
            "core/lab/lab.cpp:2: includes core/cutting/cutting.h (core/cutting is not below "
            "core/lab)");
  EXPECT_EQ(v[2], "core/stray.h: not in a room");
}
