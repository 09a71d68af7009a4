// Refuses to start on a CPU that lacks the instruction set the build targets, with a
// message instead of an "Illegal instruction" from deep inside a step. Compiled for plain
// x86-64 (CMakeLists.txt) and run as a constructor before any code built for the target.
#include <unistd.h>

#include <cstdio>

#ifndef ROCKCUT_ISA_NAME
#define ROCKCUT_ISA_NAME "x86-64"
#endif

namespace {

__attribute__((constructor(101))) void check_isa() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports(ROCKCUT_ISA_NAME)) return;
  std::fprintf(stderr,
               "rockcut: this build targets %s, which this CPU does not support; rebuild with "
               "cmake -DROCKCUT_ISA=x86-64-v3 (the same numbers, docs/regression.md)\n",
               ROCKCUT_ISA_NAME);
  _exit(2);
}

}  // namespace
