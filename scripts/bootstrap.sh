#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine:
#   scripts/bootstrap.sh run    install what is missing, build, run the main job
#   scripts/bootstrap.sh test   install what is missing, build (Release and ASan+UBSan), run the tests
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
# rockcut writes results/ under the current directory: the repository's, here.
cd "$here"
mode=${1:-run}
jobs=$(nproc)

packages=(build-essential cmake pkg-config git libeigen3-dev libtbb-dev libsqlite3-dev
  libsqlitecpp-dev libhdf5-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libspdlog-dev libnlopt-cxx-dev libboost-dev libgtest-dev libgmock-dev libbenchmark-dev sqlite3)

# The test mode reads the VTK files back with Python's vtk (tests/test_vtk_writer.cpp)
# and renders the HTML report in a real browser (tests/report_html.sh).
if [ "$mode" = test ]; then packages+=(python3-vtk9 chromium); fi

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  # gnuplot-nox conflicts with the other flavours: any gnuplot will do.
  command -v gnuplot >/dev/null 2>&1 || missing+=(gnuplot-nox)
  if ((${#missing[@]})); then
    echo "bootstrap: installing ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo=sudo
    $sudo apt-get update -q
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
}

# valijson (JSON-Schema validation of study files) is Debian's libvalijson-dev; its
# Depends pull in Qt5, MariaDB and Poco (~150 packages) for headers we do not use, so
# unless it is installed we unpack the package's headers and CMake config into .deps/.
fetch_valijson() {
  dpkg-query -W -f='${Status}' libvalijson-dev 2>/dev/null | grep -q "install ok installed" && return
  [ -f "$here/.deps/valijson/usr/share/cmake/valijson/valijsonConfig.cmake" ] && return
  local tmp
  tmp=$(mktemp -d)
  echo "bootstrap: unpacking Debian's libvalijson-dev into .deps/valijson"
  (cd "$tmp" && { apt-get download -q libvalijson-dev 2>/dev/null ||
    { apt-get update -q && apt-get download -q libvalijson-dev; }; })
  mkdir -p "$here/.deps"
  dpkg-deb -x "$tmp"/libvalijson-dev_*.deb "$here/.deps/valijson"
  rm -rf "$tmp"
}

build() {  # build DIR [cmake args...]
  local dir=$1
  shift
  # The portable build (docs/regression.md), whatever configured DIR before.
  cmake -S "$here" -B "$here/$dir" -DCMAKE_BUILD_TYPE=Release -DROCKCUT_NATIVE=OFF "$@" >/dev/null
  cmake --build "$here/$dir" -j "$jobs"
}

install_missing
fetch_valijson
case "$mode" in
  run)
    build build -DROCKCUT_BUILD_TESTS=OFF
    # The main job on its defaults: the quickstart study into results/quickstart.db.
    "$here/build/rockcut" run "$here/studies/quickstart.yaml"
    "$here/build/rockcut" status "$here/results/quickstart.db"
    # What the results say: E, S and M by depth of cut, one block per pressure, and the report.
    "$here/build/rockcut" summary "$here/results/quickstart.db" --x doc_mm --by confinement_mpa
    "$here/build/rockcut" report "$here/results/quickstart.db" --out "$here/results/quickstart-report" >/dev/null
    echo "report: $here/results/quickstart-report/index.html"
    ;;
  test)
    # Tests on whatever configured build/ before (the run mode switches them off).
    build build -DROCKCUT_BUILD_TESTS=ON
    (cd "$here/build" && ctest --output-on-failure --no-tests=error -j "$jobs")
    # The fast subset of the nightly regression against its baseline.
    "$here/build/rockcut" regress "$here/studies/nightly-ci.yaml" \
      --baseline "$here/tests/baselines/nightly-ci.json" --quiet
    # Campaigns on a real (local, single-node) Slurm cluster, when the shared tool is there.
    SLURM_INTEGRATION_SKIP_QUICKSTART=1 bash "$here/scripts/slurm-integration.sh"
    # The same suite under AddressSanitizer and UndefinedBehaviorSanitizer.
    build build-asan -DROCKCUT_SANITIZE=ON -DROCKCUT_BUILD_TESTS=ON -DROCKCUT_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
    (cd "$here/build-asan" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --output-on-failure --no-tests=error -j "$jobs")
    ;;
  *)
    echo "usage: $0 run|test" >&2
    exit 2
    ;;
esac
