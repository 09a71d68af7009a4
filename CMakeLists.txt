cmake_minimum_required(VERSION 3.25)
project(rockcut VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROCKCUT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The numbers a build gives are a property of the source only when the floating-point
# contraction is fixed (-ffp-contract=off below) and the instruction set is one that is
# named, not "whatever this CPU has". The default targets x86-64-v4 (AVX-512) where the
# configuring CPU has it and x86-64-v3 (AVX2, FMA) elsewhere; the two give bit-identical
# results, as does -march=native (the fingerprints of docs/regression.md), v4 at about
# twice the speed. A binary refuses to start on a CPU without its target's instructions.
if(NOT DEFINED ROCKCUT_ISA)
  file(STRINGS /proc/cpuinfo _flags REGEX "^flags" LIMIT_COUNT 1)
  set(_isa x86-64-v4)
  foreach(f avx512f avx512bw avx512cd avx512dq avx512vl)
    if(NOT _flags MATCHES " ${f}( |$)")
      set(_isa x86-64-v3)
    endif()
  endforeach()
endif()
set(ROCKCUT_ISA "${_isa}" CACHE STRING "-march of the portable build: x86-64-v4 (AVX-512) or x86-64-v3 (AVX2, FMA)")
option(ROCKCUT_NATIVE "Tune for this machine's CPU (-march=native): the binary runs only on CPUs like it" OFF)
option(ROCKCUT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ROCKCUT_BUILD_BENCH "Build the Google Benchmark target" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB 2021 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(spdlog 1.10 REQUIRED)
find_package(NLopt CONFIG REQUIRED NAMES nlopt_cxx CONFIGS NLoptConfig.cmake)
find_package(SQLiteCpp REQUIRED)
# Boost.Math's distributions: the normal quantile of the bond strength draws, Student t
# and Fisher F for the regression's ensemble tests.
find_package(Boost 1.74 REQUIRED)
# Debian's libvalijson-dev, installed, or its headers unpacked by scripts/bootstrap.sh
# (the installed package drags in Qt5, MariaDB and Poco through its Depends).
find_package(valijson REQUIRED PATHS ${CMAKE_SOURCE_DIR}/.deps/valijson/usr/share/cmake)

add_compile_options(-Wall -Wextra -Wpedantic)
# errno is never read after a math call; without it sqrt is one instruction that the
# bonded-pair lanes can vectorise (core/engine/simulation_forces.cpp).
add_compile_options(-fno-math-errno)
# No a*b+c fused behind the source's back: where FMA is wanted it is written. (fast is
# there to build other numerics on purpose, e.g. to measure the regression's round-off
# tolerances; docs/regression.md.)
set(ROCKCUT_FP_CONTRACT off CACHE STRING "-ffp-contract: off (portable) or fast (GCC's C++ default, not portable)")
add_compile_options(-ffp-contract=${ROCKCUT_FP_CONTRACT})
if(ROCKCUT_NATIVE)
  add_compile_options(-march=native)
  file(STRINGS /proc/cpuinfo _cpu REGEX "^model name" LIMIT_COUNT 1)
  string(REGEX REPLACE "^model name[ \t]*:[ \t]*" "" _cpu "${_cpu}")
  set(ROCKCUT_NUMERICS "native (${_cpu}), not portable")
else()
  add_compile_options(-march=${ROCKCUT_ISA} -mtune=generic)
  set(ROCKCUT_NUMERICS "portable ${ROCKCUT_ISA}")
  set(ROCKCUT_ISA_CHECK ${ROCKCUT_ISA})
endif()
string(APPEND ROCKCUT_NUMERICS ", fp-contract=${ROCKCUT_FP_CONTRACT}, ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
if(ROCKCUT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # GCC 12 under -fsanitize reports false -Wmaybe-uninitialized inside libstdc++'s
  # std::regex and std::function (56 of them, none in our code); the Release build keeps it.
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

# Version; the git commit the binary was built from is stamped at every build.
configure_file(core/base/version.h.in ${CMAKE_BINARY_DIR}/generated/core/base/version.h @ONLY)
set(ROCKCUT_GIT_COMMIT_SOURCE ${CMAKE_BINARY_DIR}/generated/core/git_commit.cpp)
set(ROCKCUT_GIT_COMMIT_STAMP ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
  -DOUT=${ROCKCUT_GIT_COMMIT_SOURCE} -P ${CMAKE_SOURCE_DIR}/scripts/git_commit.cmake)
execute_process(COMMAND ${ROCKCUT_GIT_COMMIT_STAMP})
add_custom_target(rockcut_git_commit COMMAND ${ROCKCUT_GIT_COMMIT_STAMP}
  BYPRODUCTS ${ROCKCUT_GIT_COMMIT_SOURCE} COMMENT "" VERBATIM)

# One static library a room, each naming the rooms and packages it uses. A room links
# only the rooms below it (docs/architecture.md); tests/test_layering.cpp checks the
# #include lines against the same order.
#   base < engine < io < rock < {lab, cutting} < campaign < analysis < cli
function(rockcut_room target dir)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*.cpp)
  add_library(${target} STATIC ${_sources} ${ARGN})
endfunction()

rockcut_room(rockcut_base core/base ${ROCKCUT_GIT_COMMIT_SOURCE})
add_dependencies(rockcut_base rockcut_git_commit)
target_include_directories(rockcut_base PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(rockcut_base PUBLIC ROCKCUT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  # GCC otherwise leaves Eigen's small fixed-size loops out of line in the pair kernels.
  "EIGEN_STRONG_INLINE=inline __attribute__((always_inline))")
target_link_libraries(rockcut_base PUBLIC fmt::fmt)

rockcut_room(rockcut_engine core/engine)
target_link_libraries(rockcut_engine PUBLIC rockcut_base Eigen3::Eigen TBB::tbb Boost::headers)

rockcut_room(rockcut_io core/io)
target_link_libraries(rockcut_io PUBLIC rockcut_engine hdf5::hdf5_cpp hdf5::hdf5 spdlog::spdlog)

rockcut_room(rockcut_rock core/rock)
target_link_libraries(rockcut_rock PUBLIC rockcut_io yaml-cpp)

rockcut_room(rockcut_lab core/lab)
target_link_libraries(rockcut_lab PUBLIC rockcut_rock NLopt::nlopt_cxx)

rockcut_room(rockcut_cutting core/cutting)
target_link_libraries(rockcut_cutting PUBLIC rockcut_rock)

# The study schema, the database migrations and views, compiled into the binary.
file(READ ${CMAKE_SOURCE_DIR}/schemas/study.schema.json ROCKCUT_STUDY_SCHEMA)
file(READ ${CMAKE_SOURCE_DIR}/schemas/views.sql ROCKCUT_DB_VIEWS)
file(GLOB ROCKCUT_DB_MIGRATIONS ${CMAKE_SOURCE_DIR}/schemas/db/*.sql)
list(SORT ROCKCUT_DB_MIGRATIONS)
set(ROCKCUT_DB_MIGRATIONS_CODE "")
foreach(f ${ROCKCUT_DB_MIGRATIONS})
  file(READ ${f} _sql)
  get_filename_component(_name ${f} NAME)
  string(APPEND ROCKCUT_DB_MIGRATIONS_CODE "    {\"${_name}\", R\"rockcut_sql(${_sql})rockcut_sql\"},\n")
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/schemas/study.schema.json ${CMAKE_SOURCE_DIR}/schemas/views.sql
  ${ROCKCUT_DB_MIGRATIONS} ${CMAKE_SOURCE_DIR}/schemas/db)
configure_file(campaign/schemas.h.in ${CMAKE_BINARY_DIR}/generated/campaign/schemas.h @ONLY)

rockcut_room(rockcut_campaign campaign)
target_link_libraries(rockcut_campaign PUBLIC rockcut_lab rockcut_cutting SQLiteCpp SQLite::SQLite3 valijson
  nlohmann_json::nlohmann_json yaml-cpp)
# GCC 12 raises a false -Wrestrict inside valijson's json_pointer.hpp (std::string::replace).
set_source_files_properties(campaign/study_schema.cpp PROPERTIES COMPILE_OPTIONS -Wno-restrict)

rockcut_room(rockcut_analysis campaign/analysis)
target_link_libraries(rockcut_analysis PUBLIC rockcut_campaign)

file(GLOB ROCKCUT_CLI_SOURCES CONFIGURE_DEPENDS campaign/cli/*.cpp)
add_executable(rockcut ${ROCKCUT_CLI_SOURCES})
# The start-up check of the target ISA, built for any x86-64 (the last -march wins).
set(ROCKCUT_ISA_CHECK_SOURCE ${CMAKE_SOURCE_DIR}/campaign/cli/isa_check.cpp)
set_source_files_properties(${ROCKCUT_ISA_CHECK_SOURCE} PROPERTIES COMPILE_OPTIONS "-march=x86-64;-mtune=generic")
if(ROCKCUT_ISA_CHECK)
  set_source_files_properties(${ROCKCUT_ISA_CHECK_SOURCE} PROPERTIES COMPILE_DEFINITIONS ROCKCUT_ISA_NAME="${ROCKCUT_ISA_CHECK}")
endif()
target_link_libraries(rockcut PRIVATE rockcut_analysis CLI11::CLI11)

# `cmake --install build --prefix DIR`: the binary, and beside it (DIR/share/rockcut) the
# material cards with their calibration targets, the schemas and the shipped studies. The
# installed binary finds them relative to itself (core/base/data_paths.h).
include(GNUInstallDirs)
install(TARGETS rockcut RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY materials schemas studies DESTINATION ${CMAKE_INSTALL_DATADIR}/rockcut)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/rockcut)

if(ROCKCUT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROCKCUT_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
