#include "core/rock/specimen_io.h"

#include <H5Cpp.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "core/base/fnv1a.h"
#include "core/io/file_publish.h"
#include "core/io/fingerprint.h"

namespace rockcut {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUnits = "SI: m, Pa";

// Over the values of every dataset: HDF5 notices a truncated file, but not a byte changed
// inside the data, which would otherwise load as another specimen.
std::string specimen_checksum(const Specimen& s) { return "fnv1a64:" + fingerprint_of(s); }

// File types are spelled out (little-endian IEEE) so files are identical on every platform;
// on x86-64 they equal the native types, so no conversion touches the bits.
template <class T>
struct H5Traits;
template <>
struct H5Traits<double> {
  static const H5::PredType& file() { return H5::PredType::IEEE_F64LE; }
  static const H5::PredType& mem() { return H5::PredType::NATIVE_DOUBLE; }
  static constexpr H5T_class_t kClass = H5T_FLOAT;
};
template <>
struct H5Traits<std::int32_t> {
  static const H5::PredType& file() { return H5::PredType::STD_I32LE; }
  static const H5::PredType& mem() { return H5::PredType::NATIVE_INT32; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct H5Traits<std::uint32_t> {
  static const H5::PredType& file() { return H5::PredType::STD_U32LE; }
  static const H5::PredType& mem() { return H5::PredType::NATIVE_UINT32; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};
template <>
struct H5Traits<std::uint64_t> {
  static const H5::PredType& file() { return H5::PredType::STD_U64LE; }
  static const H5::PredType& mem() { return H5::PredType::NATIVE_UINT64; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
};

// Without this a crash soon after rename() can leave an empty file under the final name,
// which the cache would then trust. Specimens are written rarely, so the cost is nil.
void sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

template <class T>
void write_dataset(const H5::Group& g, const char* name, const std::vector<T>& v,
                   hsize_t columns = 1) {
  const std::array<hsize_t, 2> dims{v.size() / columns, columns};
  const H5::DataSpace space(columns == 1 ? 1 : 2, dims.data());
  H5::DataSet ds = g.createDataSet(name, H5Traits<T>::file(), space);
  // HDF5 rejects a null buffer for a non-empty selection; an empty one needs no write.
  if (!v.empty()) ds.write(v.data(), H5Traits<T>::mem());
}

template <class T>
void write_attr(const H5::Group& g, const char* name, const T* v, hsize_t n) {
  const H5::DataSpace space = n == 1 ? H5::DataSpace(H5S_SCALAR) : H5::DataSpace(1, &n);
  g.createAttribute(name, H5Traits<T>::file(), space).write(H5Traits<T>::mem(), v);
}

void write_string_attr(const H5::Group& g, const char* name, const std::string& v) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  g.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, v);
}

void check_consistent(const Specimen& s) {
  const std::size_t n = s.radius.size();
  if (s.position.size() != n || s.zone.size() != n) {
    throw std::invalid_argument(
        fmt::format("save_specimen: inconsistent specimen: {} positions, {} radii, {} zones",
                    s.position.size(), n, s.zone.size()));
  }
  for (const BondRecord& b : s.bonds) {
    if (b.i >= n || b.j >= n) {
      throw std::invalid_argument(
          fmt::format("save_specimen: bond ({}, {}) refers past the {} balls", b.i, b.j, n));
    }
  }
}

// Writes `s` to `file` (not atomically); removes `file` and throws on failure.
void write_specimen_file(const Specimen& s, const std::string& file, const std::string& target) {
  check_consistent(s);
  try {
    const QuietHdf5Errors quiet;
    {
      const H5::H5File f(file, H5F_ACC_TRUNC);
      const H5::Group particles = f.createGroup("/particles");
      std::vector<double> position;
      position.reserve(3 * s.position.size());
      for (const Vec3& p : s.position) position.insert(position.end(), {p.x(), p.y(), p.z()});
      write_dataset(particles, "position", position, 3);
      write_dataset(particles, "radius", s.radius);
      write_dataset(particles, "zone", s.zone);

      const std::size_t m = s.bonds.size();
      std::vector<std::uint32_t> bi(m), bj(m);
      std::vector<double> radius(m), tensile(m), shear(m);
      for (std::size_t k = 0; k < m; ++k) {
        bi[k] = s.bonds[k].i;
        bj[k] = s.bonds[k].j;
        radius[k] = s.bonds[k].radius;
        tensile[k] = s.bonds[k].tensile_strength;
        shear[k] = s.bonds[k].shear_strength;
      }
      const H5::Group bonds = f.createGroup("/bonds");
      write_dataset(bonds, "i", bi);
      write_dataset(bonds, "j", bj);
      write_dataset(bonds, "radius", radius);
      write_dataset(bonds, "tensile_strength", tensile);
      write_dataset(bonds, "shear_strength", shear);

      const H5::Group root = f.openGroup("/");
      const std::int32_t dim = s.dim;
      const std::int32_t version = kSpecimenFormatVersion;
      const std::uint64_t seed = s.seed;
      write_attr(root, "format_version", &version, 1);
      write_string_attr(root, "units", kUnits);
      write_attr(root, "dim", &dim, 1);
      write_attr(root, "box_lo", s.box_lo.data(), 3);
      write_attr(root, "box_hi", s.box_hi.data(), 3);
      write_attr(root, "porosity", &s.porosity, 1);
      write_string_attr(root, "key", s.key);
      write_string_attr(root, "material_name", s.material_name);
      write_attr(root, "seed", &seed, 1);
      write_string_attr(root, "checksum", specimen_checksum(s));
    }
    sync_file(file);
  } catch (const H5::Exception& e) {
    std::error_code ignored;
    fs::remove(file, ignored);
    throw std::runtime_error(fmt::format("save_specimen: cannot write '{}': {} failed: {}", target,
                                         e.getFuncName(), e.getDetailMsg()));
  } catch (...) {
    std::error_code ignored;
    fs::remove(file, ignored);
    throw;
  }
}

// --- reading; errors here carry no file name, load_specimen adds it ---

template <class T>
std::vector<T> read_dataset(const H5::H5File& f, const std::string& name,
                            std::vector<hsize_t>* dims_out) {
  H5::DataSet ds;
  try {
    ds = f.openDataSet(name);
  } catch (const H5::Exception&) {
    throw std::runtime_error("missing dataset " + name);
  }
  if (ds.getTypeClass() != H5Traits<T>::kClass) {
    throw std::runtime_error("dataset " + name + " has the wrong type class");
  }
  const H5::DataSpace space = ds.getSpace();
  std::vector<hsize_t> dims(static_cast<std::size_t>(space.getSimpleExtentNdims()));
  space.getSimpleExtentDims(dims.data());
  std::vector<T> v(static_cast<std::size_t>(space.getSimpleExtentNpoints()));
  if (!v.empty()) ds.read(v.data(), H5Traits<T>::mem());
  *dims_out = std::move(dims);
  return v;
}

// Reads a 1-D dataset of exactly `n` elements.
template <class T>
std::vector<T> read_column(const H5::H5File& f, const std::string& name, std::size_t n) {
  std::vector<hsize_t> dims;
  std::vector<T> v = read_dataset<T>(f, name, &dims);
  if (dims.size() != 1 || v.size() != n) {
    throw std::runtime_error(
        fmt::format("dataset {} has {} elements in {} dimensions, expected {} in 1", name, v.size(),
                    dims.size(), n));
  }
  return v;
}

H5::Attribute open_attr(const H5::Group& root, const char* name, H5T_class_t cls) {
  if (!root.attrExists(name)) throw std::runtime_error(fmt::format("missing attribute {}", name));
  H5::Attribute a = root.openAttribute(name);
  if (a.getTypeClass() != cls) {
    throw std::runtime_error(fmt::format("attribute {} has the wrong type class", name));
  }
  return a;
}

template <class T>
void read_attr(const H5::Group& root, const char* name, T* v, hsize_t n) {
  const H5::Attribute a = open_attr(root, name, H5Traits<T>::kClass);
  if (static_cast<hsize_t>(a.getSpace().getSimpleExtentNpoints()) != n) {
    throw std::runtime_error(fmt::format("attribute {} should have {} element(s)", name, n));
  }
  a.read(H5Traits<T>::mem(), v);
}

std::string read_string_attr(const H5::Group& root, const char* name) {
  const H5::Attribute a = open_attr(root, name, H5T_STRING);
  std::string v;
  a.read(a.getStrType(), v);
  return v;
}

Specimen read_specimen_file(const std::string& path) {
  if (!fs::is_regular_file(path)) throw std::runtime_error("no such file");
  if (!H5::H5File::isHdf5(path)) throw std::runtime_error("not an HDF5 file");
  const H5::H5File f(path, H5F_ACC_RDONLY);
  const H5::Group root = f.openGroup("/");

  // Checked first so a file from a future format gets a clear message.
  std::int32_t version = 0;
  read_attr(root, "format_version", &version, 1);
  if (version != kSpecimenFormatVersion) {
    throw std::runtime_error(
        fmt::format("format_version {}, expected {}", version, kSpecimenFormatVersion));
  }

  Specimen s;
  std::int32_t dim = 0;
  read_attr(root, "dim", &dim, 1);
  if (dim != 2 && dim != 3) throw std::runtime_error(fmt::format("dim {} is not 2 or 3", dim));
  s.dim = dim;
  read_attr(root, "box_lo", s.box_lo.data(), 3);
  read_attr(root, "box_hi", s.box_hi.data(), 3);
  read_attr(root, "porosity", &s.porosity, 1);
  std::uint64_t seed = 0;
  read_attr(root, "seed", &seed, 1);
  s.seed = seed;
  s.key = read_string_attr(root, "key");
  s.material_name = read_string_attr(root, "material_name");

  std::vector<hsize_t> dims;
  s.radius = read_dataset<double>(f, "/particles/radius", &dims);
  const std::size_t n = s.radius.size();
  if (dims.size() != 1) throw std::runtime_error("dataset /particles/radius is not 1-D");
  const std::vector<double> position = read_dataset<double>(f, "/particles/position", &dims);
  if (dims.size() != 2 || dims[0] != n || dims[1] != 3) {
    throw std::runtime_error(
        fmt::format("dataset /particles/position is not {} x 3 (radius has {})", n, n));
  }
  s.position.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    s.position[k] = Vec3(position[3 * k], position[3 * k + 1], position[3 * k + 2]);
  }
  s.zone = read_column<std::int32_t>(f, "/particles/zone", n);

  const std::vector<std::uint32_t> bi = read_dataset<std::uint32_t>(f, "/bonds/i", &dims);
  const std::size_t m = bi.size();
  if (dims.size() != 1) throw std::runtime_error("dataset /bonds/i is not 1-D");
  const auto bj = read_column<std::uint32_t>(f, "/bonds/j", m);
  const auto radius = read_column<double>(f, "/bonds/radius", m);
  const auto tensile = read_column<double>(f, "/bonds/tensile_strength", m);
  const auto shear = read_column<double>(f, "/bonds/shear_strength", m);
  s.bonds.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    if (bi[k] >= n || bj[k] >= n) {
      throw std::runtime_error(
          fmt::format("bond {} joins balls {} and {}, but there are {}", k, bi[k], bj[k], n));
    }
    s.bonds[k] = BondRecord{bi[k], bj[k], radius[k], tensile[k], shear[k]};
  }
  if (root.attrExists("checksum")) {  // files written before it have none
    const std::string stored = read_string_attr(root, "checksum"), found = specimen_checksum(s);
    if (stored != found)
      throw std::runtime_error(
          fmt::format("checksum {} does not match the contents ({})", stored, found));
  }
  return s;
}

}  // namespace

void save_specimen(const Specimen& s, const std::string& path) {
  const std::string tmp = unique_temp_path(path);
  write_specimen_file(s, tmp, path);
  publish_file(tmp, path, "save_specimen");
}

Specimen load_specimen(const std::string& path) {
  const QuietHdf5Errors quiet;
  try {
    return read_specimen_file(path);
  } catch (const H5::Exception& e) {
    throw std::runtime_error(
        fmt::format("load_specimen: '{}': {} failed: {}", path, e.getFuncName(), e.getDetailMsg()));
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("load_specimen: '{}': {}", path, e.what()));
  }
}

std::string hash_key(const std::string& text) {
  Fnv1a h;
  h.add(text);  // bytes, not signed chars: same hash everywhere
  return h.hex();
}

std::string specimen_cache_path(const std::string& cache_dir, const std::string& key) {
  return (fs::path(cache_dir) / (key + ".h5")).string();
}

Specimen cached_specimen(const std::string& cache_dir, const std::string& key,
                         const std::function<Specimen()>& build) {
  if (key.empty() || key == "." || key == ".." || key.find('/') != std::string::npos) {
    throw std::invalid_argument(fmt::format("cached_specimen: bad key '{}'", key));
  }
  fs::create_directories(cache_dir);
  const std::string path = specimen_cache_path(cache_dir, key);
  bool unreadable = false;
  if (fs::exists(path)) {
    try {
      return load_specimen(path);
    } catch (const std::runtime_error& e) {
      // A truncated or damaged entry (a full disk, a copy cut short) is only a cache miss.
      spdlog::warn("specimen cache: {} is unreadable, building it again ({})", path, e.what());
      unreadable = true;
    }
  }

  Specimen s = build();
  const std::string tmp = unique_temp_path(path);
  write_specimen_file(s, tmp, path);
  if (unreadable) {  // replace it: link() below would keep the bad file
    publish_file(tmp, path, "cached_specimen");
    return s;
  }
  std::error_code ignored;
  // link() publishes only if nobody did yet, where rename() would silently replace a
  // winner that other callers may already have loaded.
  std::error_code ec;
  fs::create_hard_link(tmp, path, ec);
  if (!ec) {
    fs::remove(tmp, ignored);
    return s;
  }
  if (ec == std::errc::file_exists || fs::exists(path)) {
    fs::remove(tmp, ignored);
    return load_specimen(path);
  }
  // Filesystems without hard links: rename() is still atomic, last writer wins.
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ignored);
    throw std::runtime_error(
        fmt::format("cached_specimen: cannot rename '{}' to '{}': {}", tmp, path, ec.message()));
  }
  return s;
}

}  // namespace rockcut
