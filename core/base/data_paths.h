// Where rockcut reads its shipped data (material cards, calibration targets, studies) and
// where it writes what it computes. The binary works from its build tree, from an
// installed tree (`cmake --install build --prefix DIR`) and from a copy on a cluster's
// shared path alike: nothing it writes goes into the source tree it was compiled from.
#pragma once

#include <string>

namespace rockcut {

// The folder holding materials/ (cards and materials/targets/) and studies/:
// $ROCKCUT_DATA_DIR when set; else <prefix>/share/rockcut when the running binary is
// <prefix>/bin/rockcut of an installed tree; else the source tree it was built from.
std::string data_dir();

// Where results go when no --db / --out says otherwise: $ROCKCUT_RESULTS_DIR when set,
// else results/ under the current directory (absolute).
std::string results_dir();

}  // namespace rockcut
