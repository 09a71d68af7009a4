# Google Benchmark target for the kernel; timings live here, never in the tests.
add_executable(rockcut_bench kernel_bench.cpp)
target_link_libraries(rockcut_bench PRIVATE rockcut_rock benchmark::benchmark)
target_compile_definitions(rockcut_bench PRIVATE
  ROCKCUT_BENCH_PACKING="${CMAKE_SOURCE_DIR}/../shared/bench/packing-20k.txt")
