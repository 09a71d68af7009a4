// The frictionless walls that hold the rock block of a cutting test (brief section 5).
// `block`: bottom and four lateral walls, the entry one below the cutter's path, the far
// one taller than the block to stop it rotating. `slab` (the slab test): the sample is
// as wide as the groove, and the entry and side walls reach only half its height, so the
// rock above is free to break out sideways as in a sawn band of the laboratory test.
#pragma once

#include <string>
#include <vector>

#include "core/engine/walls.h"

namespace rockcut {

enum class CutSetup { Block, Slab };

CutSetup cut_setup(const std::string& name);  // std::invalid_argument naming the known ones
std::string cut_setup_name(CutSetup s);
std::vector<std::string> cut_setup_names();

struct ContainerSpec {
  int dim = 3;
  CutSetup setup = CutSetup::Block;
  double length = 0.0, width = 0.0, height = 0.0;  // the block, m (width unused in 2D)
  double entry_top = 0.0;  // the entry wall's top, below the cutter's path, m
  double far_top = 0.0;    // the far wall's top, above the block, m
  double stiffness = 0.0;  // N/m
};

// Adds the container's walls ("bottom", "entry", "far", and "y-", "y+" in 3D).
void add_cut_container(WallSet& w, const ContainerSpec& c);

}  // namespace rockcut
