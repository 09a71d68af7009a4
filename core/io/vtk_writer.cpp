#include "core/io/vtk_writer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <map>
#include <stdexcept>
#include <string_view>

#include "core/engine/walls.h"
#include "core/io/file_publish.h"
#include "core/io/xml_escape.h"

namespace rockcut {

namespace {

using Buffer = fmt::memory_buffer;

// VTK's ASCII parser reads with operator>>, which takes no "nan" or "inf".
double finite(double x) {
  if (std::isnan(x)) return 0.0;
  if (std::isinf(x))
    return x > 0 ? std::numeric_limits<double>::max() : -std::numeric_limits<double>::max();
  return x;
}

// The shortest text that reads back as the same double.
void put(Buffer& buf, double x) { fmt::format_to(std::back_inserter(buf), "{}", finite(x)); }
void put(Buffer& buf, std::int64_t x) { fmt::format_to(std::back_inserter(buf), "{}", x); }

void append(Buffer& buf, std::string_view s) { buf.append(s.data(), s.data() + s.size()); }

// Writes `n` values, `per_line` a line, value(k) giving the k-th.
template <class F>
void put_values(Buffer& buf, std::size_t n, std::size_t per_line, F value) {
  for (std::size_t k = 0; k < n; ++k) {
    put(buf, value(k));
    buf.push_back(k + 1 == n || (k + 1) % per_line == 0 ? '\n' : ' ');
  }
}

void open_array(Buffer& buf, const char* type, const char* name, int components) {
  fmt::format_to(std::back_inserter(buf), "        <DataArray type=\"{}\"", type);
  if (name != nullptr) fmt::format_to(std::back_inserter(buf), " Name=\"{}\"", name);
  if (components > 1)
    fmt::format_to(std::back_inserter(buf), " NumberOfComponents=\"{}\"", components);
  append(buf, " format=\"ascii\">\n");
}

void close_array(Buffer& buf) { append(buf, "        </DataArray>\n"); }

void scalar_array(Buffer& buf, const char* name, const std::vector<double>& values) {
  open_array(buf, "Float64", name, 1);
  put_values(buf, values.size(), 8, [&](std::size_t k) { return values[k]; });
  close_array(buf);
}

void int_array(Buffer& buf, const char* type, const char* name,
               const std::vector<std::int64_t>& values) {
  open_array(buf, type, name, 1);
  put_values(buf, values.size(), 12, [&](std::size_t k) { return values[k]; });
  close_array(buf);
}

void vector_array(Buffer& buf, const char* name, const std::vector<Vec3>& values) {
  open_array(buf, "Float64", name, 3);
  put_values(buf, 3 * values.size(), 3, [&](std::size_t k) { return values[k / 3][k % 3]; });
  close_array(buf);
}

// Cells of one kind (Verts, Lines or Polys): `count` cells of `size` consecutive points
// starting at point `first`.
void cells(Buffer& buf, const char* kind, std::size_t count, std::size_t size, std::size_t first) {
  fmt::format_to(std::back_inserter(buf), "      <{}>\n", kind);
  open_array(buf, "Int64", "connectivity", 1);
  put_values(buf, count * size, std::max<std::size_t>(size, 12 / size * size),
             [&](std::size_t k) { return static_cast<std::int64_t>(first + k); });
  close_array(buf);
  open_array(buf, "Int64", "offsets", 1);
  put_values(buf, count, 12,
             [&](std::size_t k) { return static_cast<std::int64_t>((k + 1) * size); });
  close_array(buf);
  fmt::format_to(std::back_inserter(buf), "      </{}>\n", kind);
}

struct PieceCounts {
  std::size_t points = 0, verts = 0, lines = 0, polys = 0;
};

void begin_file(Buffer& buf, const std::string& field_data) {
  append(buf,
         "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
         "  <PolyData>\n");
  append(buf, field_data);
}

void begin_piece(Buffer& buf, const PieceCounts& n) {
  fmt::format_to(std::back_inserter(buf),
                 "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" "
                 "NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
                 n.points, n.verts, n.lines, n.polys);
}

void points(Buffer& buf, const std::vector<Vec3>& x) {
  append(buf, "      <Points>\n");
  vector_array(buf, "Points", x);
  append(buf, "      </Points>\n");
}

void end_file(Buffer& buf) {
  append(buf,
         "    </Piece>\n"
         "  </PolyData>\n"
         "</VTKFile>\n");
}

// Writes `buf` to a temporary file beside `path` and renames it into place.
void publish(const Buffer& buf, const std::string& path, const char* who) {
  const std::string tmp = unique_temp_path(path);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr)
    throw std::runtime_error(fmt::format("{}: cannot open '{}' for writing", who, tmp));
  const bool written = std::fwrite(buf.data(), 1, buf.size(), f) == buf.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    remove_quietly(tmp);
    throw std::runtime_error(fmt::format("{}: cannot write '{}'", who, tmp));
  }
  publish_file(tmp, path, who);
}

template <class T>
void check_size(const std::vector<T>& v, std::size_t n, const char* field) {
  if (!v.empty() && v.size() != n)
    throw std::invalid_argument(
        fmt::format("write_particles_vtp: '{}' has {} entries for {} balls", field, v.size(), n));
}

}  // namespace

void write_particles_vtp(const ParticleSnapshot& s, const std::string& path) {
  const std::size_t n = s.x.size();
  if (s.radius.size() != n)
    throw std::invalid_argument(fmt::format(
        "write_particles_vtp: 'radius' has {} entries for {} balls", s.radius.size(), n));
  check_size(s.v, n, "v");
  check_size(s.zone, n, "zone");
  check_size(s.damage, n, "damage");
  check_size(s.id, n, "id");

  Buffer buf;
  buf.reserve(200 + n * 160);
  begin_file(buf, "");
  begin_piece(buf, {.points = n, .verts = n});
  append(buf, "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n");
  scalar_array(buf, "radius", s.radius);
  open_array(buf, "Float64", "velocity", 3);
  put_values(buf, 3 * n, 3, [&](std::size_t k) { return s.v.empty() ? 0.0 : s.v[k / 3][k % 3]; });
  close_array(buf);
  open_array(buf, "Float64", "speed", 1);
  put_values(buf, n, 8, [&](std::size_t k) { return s.v.empty() ? 0.0 : s.v[k].norm(); });
  close_array(buf);
  open_array(buf, "Int32", "zone", 1);
  put_values(buf, n, 16,
             [&](std::size_t k) { return std::int64_t{s.zone.empty() ? 0 : s.zone[k]}; });
  close_array(buf);
  open_array(buf, "Float64", "damage", 1);
  put_values(buf, n, 8, [&](std::size_t k) { return s.damage.empty() ? 0.0 : s.damage[k]; });
  close_array(buf);
  open_array(buf, "Int64", "id", 1);
  put_values(buf, n, 12, [&](std::size_t k) {
    return static_cast<std::int64_t>(s.id.empty() ? k : std::size_t{s.id[k]});
  });
  close_array(buf);
  append(buf, "      </PointData>\n");
  points(buf, s.x);
  cells(buf, "Verts", n, 1, 0);
  end_file(buf);
  publish(buf, path, "write_particles_vtp");
}

void write_cracks_vtp(const std::vector<CrackLine>& cracks, const std::string& path) {
  const std::size_t n = cracks.size();
  std::vector<Vec3> x;
  x.reserve(2 * n);
  std::vector<std::int64_t> mode;
  std::vector<double> time;
  mode.reserve(n);
  time.reserve(n);
  for (const CrackLine& c : cracks) {
    x.push_back(c.a);
    x.push_back(c.b);
    mode.push_back(c.mode);
    time.push_back(c.time);
  }
  Buffer buf;
  buf.reserve(200 + n * 200);
  begin_file(buf, "");
  begin_piece(buf, {.points = 2 * n, .lines = n});
  append(buf, "      <CellData Scalars=\"mode\">\n");
  int_array(buf, "Int32", "mode", mode);
  scalar_array(buf, "time", time);
  append(buf, "      </CellData>\n");
  points(buf, x);
  cells(buf, "Lines", n, 2, 0);
  end_file(buf);
  publish(buf, path, "write_cracks_vtp");
}

void write_mesh_vtp(const std::vector<MeshFace>& faces, const std::string& path) {
  // VTK numbers cells Verts, Lines, Polys, Strips: every segment before any triangle.
  std::vector<Vec3> x, force;
  std::vector<std::int64_t> face_id;
  std::size_t lines = 0, polys = 0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (const auto& s : faces[f].segments) {
      x.insert(x.end(), s.begin(), s.end());
      face_id.push_back(static_cast<std::int64_t>(f));
      force.push_back(faces[f].force);
      ++lines;
    }
  }
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (const auto& t : faces[f].triangles) {
      x.insert(x.end(), t.begin(), t.end());
      face_id.push_back(static_cast<std::int64_t>(f));
      force.push_back(faces[f].force);
      ++polys;
    }
  }

  // Field data: the face names as a string array (ASCII strings are their character
  // codes, each ended by a 0) and each face's force.
  Buffer field;
  std::vector<Vec3> face_force;
  if (!faces.empty()) {
    append(field, "    <FieldData>\n");
    fmt::format_to(std::back_inserter(field),
                   "        <DataArray type=\"String\" Name=\"face_names\" "
                   "NumberOfTuples=\"{}\" format=\"ascii\">\n",
                   faces.size());
    for (const MeshFace& f : faces) {
      for (char c : f.name) {
        if (c == '\0') continue;
        fmt::format_to(std::back_inserter(field), "{} ",
                       static_cast<int>(static_cast<unsigned char>(c)));
      }
      append(field, "0\n");
    }
    close_array(field);
    for (const MeshFace& f : faces) face_force.push_back(f.force);
    fmt::format_to(std::back_inserter(field),
                   "        <DataArray type=\"Float64\" Name=\"face_force\" "
                   "NumberOfComponents=\"3\" NumberOfTuples=\"{}\" format=\"ascii\">\n",
                   faces.size());
    put_values(field, 3 * face_force.size(), 3,
               [&](std::size_t k) { return face_force[k / 3][k % 3]; });
    close_array(field);
    append(field, "    </FieldData>\n");
  }

  Buffer buf;
  buf.reserve(field.size() + 400 + x.size() * 60 + face_id.size() * 80);
  begin_file(buf, std::string(field.data(), field.size()));
  begin_piece(buf, {.points = x.size(), .lines = lines, .polys = polys});
  append(buf, "      <CellData Scalars=\"face_id\" Vectors=\"force\">\n");
  int_array(buf, "Int32", "face_id", face_id);
  vector_array(buf, "force", force);
  append(buf, "      </CellData>\n");
  points(buf, x);
  cells(buf, "Lines", lines, 2, 0);
  cells(buf, "Polys", polys, 3, 2 * lines);
  end_file(buf);
  publish(buf, path, "write_mesh_vtp");
}

void write_pvd(const std::vector<std::pair<double, std::string>>& entries,
               const std::string& path) {
  Buffer buf;
  append(buf,
         "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n");
  for (const auto& [timestep, file] : entries) {
    append(buf, "    <DataSet timestep=\"");
    put(buf, timestep);
    fmt::format_to(std::back_inserter(buf), "\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                   xml_escape(file));
  }
  append(buf,
         "  </Collection>\n"
         "</VTKFile>\n");
  publish(buf, path, "write_pvd");
}

std::vector<MeshFace> mesh_faces(const WallSet& walls, int wall) {
  std::vector<MeshFace> out;
  std::map<std::string, std::size_t> by_name;
  for (const WallFace& f : walls.faces()) {
    if (f.kind == FaceKind::Plane || (wall >= 0 && f.wall != wall)) continue;
    auto [it, fresh] = by_name.try_emplace(f.name, out.size());
    if (fresh) {
      out.emplace_back();
      out.back().name = f.name;
    }
    MeshFace& m = out[it->second];
    if (f.kind == FaceKind::Triangle) {
      m.triangles.push_back({f.a, f.b, f.c});
    } else {
      m.segments.push_back({f.a, f.b});
    }
    m.force += f.force;
  }
  return out;
}

}  // namespace rockcut
