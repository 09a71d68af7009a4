// Specimen files (HDF5) and the on-disk specimen cache.
//
// File layout, format_version 1 (sizes: N balls, M bonds; either may be 0):
//   /particles/position          N x 3 float64, m
//   /particles/radius            N     float64, m
//   /particles/zone              N     int32
//   /bonds/i, /bonds/j           M     uint32 (ball indices, < N)
//   /bonds/radius                M     float64, m
//   /bonds/tensile_strength      M     float64, Pa
//   /bonds/shear_strength        M     float64, Pa
//   attributes on "/": dim (int32), box_lo, box_hi (3 float64), porosity (float64),
//   key, material_name, units (strings), seed (uint64), format_version (int32 = 1),
//   checksum ("fnv1a64:" + 16 hex digits over the datasets' values; older files have none).
#pragma once

#include <functional>
#include <string>

#include "core/engine/specimen.h"

namespace rockcut {

inline constexpr int kSpecimenFormatVersion = 1;

// Writes to a temporary file beside `path`, then rename()s it into place, so readers never
// see a half-written file. Throws std::runtime_error naming the file on failure.
void save_specimen(const Specimen& s, const std::string& path);

// Bit-exact inverse of save_specimen. Throws std::runtime_error naming the file when it is
// missing, not HDF5, of another format version, has missing or inconsistent datasets, or
// contents that do not match its checksum.
Specimen load_specimen(const std::string& path);

// FNV-1a 64 over the bytes of `text` (offset basis 0xcbf29ce484222325, prime 0x100000001b3),
// printed as 16 lowercase hex digits. Defined on bytes, so it is the same on every platform:
// hash_key("") == "cbf29ce484222325", hash_key("a") == "af63dc4c8601ec8c".
// Not cryptographic; it only has to tell specimen specs apart.
std::string hash_key(const std::string& text);

// Where the cache keeps the specimen of `key`: <cache_dir>/<key>.h5.
std::string specimen_cache_path(const std::string& cache_dir, const std::string& key);

// Returns the specimen stored as cache_dir/<key>.h5, calling build() and storing its result
// only when that file does not exist yet, or cannot be loaded (truncated, corrupt: it is
// replaced, with a warning; only a failing build() throws). cache_dir is created if needed.
//
// Several processes (or threads) may race on the same key: each builds and writes its own
// temporary file, and the first to publish wins. Losers discard their build and return the
// winner's file, so every caller sees the same bits even if build() is not deterministic.
// `key` must be a plain file name (non-empty, no '/').
Specimen cached_specimen(const std::string& cache_dir, const std::string& key,
                         const std::function<Specimen()>& build);

}  // namespace rockcut
