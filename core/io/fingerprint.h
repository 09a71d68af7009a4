// Bit-level fingerprints of what the engine computes: a hash of every double's bits (and
// every index) of a packing or a table of signals. Two builds or machines that agree on
// a fingerprint computed the same numbers to the last bit; one differing bit anywhere
// changes it. `rockcut fingerprint` prints a set of them (docs/regression.md).
#pragma once

#include <string>

#include "core/engine/specimen.h"
#include "core/io/table_io.h"

namespace rockcut {

// Positions, radii, zones and bonds (ends, radius, strengths), in storage order (also the
// specimen file's checksum).
std::string fingerprint_of(const Specimen& s);

// Every column's name and values, in column order (attributes left out: they carry
// wall times and file provenance).
std::string fingerprint_of(const Table& t);

}  // namespace rockcut
