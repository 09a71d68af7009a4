#include <cstdio>
#include "core/version.h"
int main() { std::printf("rockcut %s (%s)\n", rockcut::kVersion, rockcut::kGitCommit); }
