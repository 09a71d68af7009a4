#include "core/io/table_io.h"

#include <H5Cpp.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <stdexcept>
#include <system_error>

#include "core/io/file_publish.h"

extern char** environ;  // NOLINT: POSIX provides it undeclared

namespace rockcut {

std::size_t Table::rows() const { return columns.empty() ? 0 : columns.front().values.size(); }

const Column& Table::col(const std::string& name) const {
  for (const Column& c : columns) {
    if (c.name == name) return c;
  }
  throw std::out_of_range("Table::col: no column '" + name + "'");
}

namespace {

namespace fs = std::filesystem;

// Owns a raw HDF5 id, for the few calls the C++ API does not wrap.
class Hid {
 public:
  Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Hid() {
    if (id_ >= 0) close_(id_);
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  hid_t get() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void check_lengths(const Table& t, const char* who) {
  for (const Column& c : t.columns) {
    if (c.values.size() != t.rows()) {
      throw std::invalid_argument(fmt::format("{}: column '{}' has {} rows, '{}' has {}", who,
                                              c.name, c.values.size(), t.columns.front().name,
                                              t.rows()));
    }
  }
}

// --- CSV ---

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

class FileWriter {
 public:
  FileWriter(const std::string& path, const char* who) : path_(path), who_(who) {
    f_ = std::fopen(path.c_str(), "wb");
    if (!f_) fail();
  }
  ~FileWriter() {
    if (f_) std::fclose(f_);
  }
  FileWriter(const FileWriter&) = delete;
  FileWriter& operator=(const FileWriter&) = delete;
  void write(const fmt::memory_buffer& buf) {
    if (std::fwrite(buf.data(), 1, buf.size(), f_) != buf.size()) fail();
  }
  void close() {
    const int rc = std::fclose(f_);
    f_ = nullptr;
    if (rc != 0) fail();
  }

 private:
  [[noreturn]] void fail() const {
    throw std::runtime_error(
        fmt::format("{}: cannot write '{}': {}", who_, path_, std::strerror(errno)));
  }
  std::string path_;
  const char* who_;
  std::FILE* f_ = nullptr;
};

// Writes `rows` lines of `columns`, separated by `sep`, flushing in chunks so large signals
// need not fit in one string.
void write_rows(FileWriter& out, fmt::memory_buffer& buf, const std::vector<const Column*>& columns,
                std::size_t rows, char sep) {
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c > 0) buf.push_back(sep);
      fmt::format_to(std::back_inserter(buf), "{}", columns[c]->values[r]);
    }
    buf.push_back('\n');
    if (buf.size() > (1u << 20)) {
      out.write(buf);
      buf.clear();
    }
  }
  out.write(buf);
  buf.clear();
}

// --- HDF5 ---

void write_string_attr(const H5::H5Object& obj, const std::string& name, const std::string& v) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, v);
}

std::string read_string_attr(const H5::Attribute& a) {
  std::string v;
  a.read(a.getStrType(), v);
  return v;
}

constexpr unsigned kCreationOrder = H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED;

bool is_root(const std::string& group) {
  return group.empty() || group.find_first_not_of('/') == std::string::npos;
}

H5::Group create_group(const H5::H5File& f, const std::string& group) {
  if (is_root(group)) return f.openGroup("/");
  const Hid lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  const Hid gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  if (lcpl.get() < 0 || gcpl.get() < 0 || H5Pset_create_intermediate_group(lcpl.get(), 1) < 0 ||
      H5Pset_link_creation_order(gcpl.get(), kCreationOrder) < 0) {
    throw std::runtime_error("cannot set up group properties");
  }
  const Hid g(H5Gcreate2(f.getId(), group.c_str(), lcpl.get(), gcpl.get(), H5P_DEFAULT), H5Gclose);
  if (g.get() < 0) throw std::runtime_error("cannot create group " + group);
  return f.openGroup(group);
}

herr_t collect_hard_link(hid_t /*group*/, const char* name, const H5L_info_t* info, void* out) {
  try {
    if (info->type == H5L_TYPE_HARD)
      static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  } catch (...) {
    return -1;  // an exception must not unwind through HDF5's C frames
  }
}

std::vector<std::string> link_names(const H5::Group& g) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  // Creation order is only indexed in files that asked for it; others fall back to names.
  if (H5Literate(g.getId(), H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, collect_hard_link, &names) >=
      0) {
    return names;
  }
  names.clear();
  idx = 0;
  if (H5Literate(g.getId(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect_hard_link, &names) < 0) {
    throw std::runtime_error("cannot list the group");
  }
  return names;
}

Table read_table_file(const std::string& path, const std::string& group) {
  if (!fs::is_regular_file(path)) throw std::runtime_error("no such file");
  if (!H5::H5File::isHdf5(path)) throw std::runtime_error("not an HDF5 file");
  const H5::H5File f(path, H5F_ACC_RDONLY);
  const std::string gname = is_root(group) ? "/" : group;
  H5::Group g;
  try {
    g = f.openGroup(gname);
  } catch (const H5::Exception&) {
    throw std::runtime_error("no group " + gname);
  }

  Table t;
  for (const std::string& name : link_names(g)) {
    if (g.childObjType(name) != H5O_TYPE_DATASET) continue;
    const H5::DataSet ds = g.openDataSet(name);
    const H5T_class_t cls = ds.getTypeClass();
    const H5::DataSpace space = ds.getSpace();
    if ((cls != H5T_FLOAT && cls != H5T_INTEGER) || space.getSimpleExtentNdims() != 1) continue;
    Column c;
    c.name = name;
    c.values.resize(static_cast<std::size_t>(space.getSimpleExtentNpoints()));
    if (!c.values.empty()) ds.read(c.values.data(), H5::PredType::NATIVE_DOUBLE);
    if (ds.attrExists("unit")) {
      const H5::Attribute a = ds.openAttribute("unit");
      if (a.getTypeClass() == H5T_STRING) c.unit = read_string_attr(a);
    }
    t.columns.push_back(std::move(c));
  }
  for (const Column& c : t.columns) {
    if (c.values.size() != t.rows()) {
      throw std::runtime_error(fmt::format("column '{}' has {} rows, '{}' has {}", c.name,
                                           c.values.size(), t.columns.front().name, t.rows()));
    }
  }
  const int n_attrs = g.getNumAttrs();
  for (int k = 0; k < n_attrs; ++k) {
    const H5::Attribute a = g.openAttribute(static_cast<unsigned>(k));
    if (a.getTypeClass() == H5T_STRING) t.attributes[a.getName()] = read_string_attr(a);
  }
  return t;
}

// --- gnuplot ---

// What `command -v` does for a plain name, without a shell.
std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr || *path == '\0') return {};
  const std::string dirs = path;
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    std::size_t end = dirs.find(':', begin);
    if (end == std::string::npos) end = dirs.size();
    const std::string dir = dirs.substr(begin, end - begin);
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / program;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) {
      return candidate.string();
    }
    begin = end + 1;
  }
  return {};
}

// Single-quoted gnuplot strings take everything literally except '' for a quote.
std::string gp_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') {
      out += "''";
    } else if (c == '\n' || c == '\r') {
      out += ' ';  // a newline would end the command
    } else {
      out += c;
    }
  }
  return out + '\'';
}

// Runs `program script` and waits; true when it exits with status 0.
// Runs `program script` with its stdout and stderr in `log` (gnuplot's warnings, such as
// "empty x range" for a one-point series, are not the user's business; its errors are
// read back from the log when it fails).
bool run_program(const std::string& program, const std::string& script, const std::string& log) {
  std::string arg0 = program;
  std::string arg1 = script;
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  posix_spawn_file_actions_t actions;
  if (posix_spawn_file_actions_init(&actions) != 0) return false;
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return false;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return false;
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// The first line of gnuplot's log that is not a warning: what stopped the plot.
std::string gnuplot_error(const std::string& log) {
  std::ifstream in(log);
  std::string first, line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t^") == std::string::npos) continue;
    if (first.empty()) first = line;
    if (line.find("arning") == std::string::npos) return line;
  }
  return first;
}

}  // namespace

void write_csv(const Table& t, const std::string& path) {
  check_lengths(t, "write_csv");
  const std::string tmp = unique_temp_path(path);
  try {
    FileWriter out(tmp, "write_csv");
    fmt::memory_buffer buf;
    std::vector<const Column*> columns;
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      const Column& col = t.columns[c];
      if (c > 0) buf.push_back(',');
      const std::string head = col.unit.empty() ? col.name : col.name + " [" + col.unit + "]";
      fmt::format_to(std::back_inserter(buf), "{}", csv_field(head));
      columns.push_back(&col);
    }
    buf.push_back('\n');
    write_rows(out, buf, columns, t.rows(), ',');
    out.close();
  } catch (...) {
    remove_quietly(tmp);
    throw;
  }
  publish_file(tmp, path, "write_csv");
}

namespace {

// One CSV record split into fields, RFC 4180 quotes undone.
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"', ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

}  // namespace

TextTable read_csv_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot open '{}'", path));
  TextTable t;
  std::string line;
  if (!std::getline(in, line))
    throw std::runtime_error(fmt::format("{}: empty file, no header", path));
  t.header = csv_fields(line);
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty() || line == "\r") continue;
    auto fields = csv_fields(line);
    if (fields.size() != t.header.size())
      throw std::runtime_error(fmt::format("{}:{}: {} fields where the header has {}", path, n,
                                           fields.size(), t.header.size()));
    t.rows.push_back(std::move(fields));
    t.lines.push_back(n);
  }
  return t;
}

Table read_csv(const std::string& path) {
  const TextTable text = read_csv_text(path);
  Table t;
  for (const std::string& h : text.header) {
    Column c;
    const auto open = h.rfind(" [");
    if (open != std::string::npos && h.size() > open + 2 && h.back() == ']') {
      c.name = h.substr(0, open);
      c.unit = h.substr(open + 2, h.size() - open - 3);
    } else {
      c.name = h;
    }
    t.columns.push_back(std::move(c));
  }
  for (std::size_t r = 0; r < text.rows.size(); ++r) {
    for (std::size_t k = 0; k < text.header.size(); ++k) {
      const std::string& f = text.rows[r][k];
      double v = std::numeric_limits<double>::quiet_NaN();
      if (!f.empty()) {
        const std::optional<double> n = parse_number(f);
        if (!n)
          throw std::runtime_error(fmt::format("{}:{}: column '{}': '{}' is not a number", path,
                                               text.lines[r], t.columns[k].name, f));
        v = *n;
      }
      t.columns[k].values.push_back(v);
    }
  }
  return t;
}

std::optional<double> parse_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') return std::nullopt;
  return v;
}

void write_hdf5(const Table& t, const std::string& path, const std::string& group) {
  check_lengths(t, "write_hdf5");
  std::set<std::string> seen;
  for (const Column& c : t.columns) {
    if (c.name.empty() || c.name == "." || c.name.find('/') != std::string::npos ||
        !seen.insert(c.name).second) {
      throw std::invalid_argument(
          fmt::format("write_hdf5: column name '{}' is empty, has a '/' or repeats", c.name));
    }
  }
  const std::string tmp = unique_temp_path(path);
  try {
    const QuietHdf5Errors quiet;
    const H5::FileCreatPropList fcpl;
    // The root's link order comes from the file creation list.
    if (H5Pset_link_creation_order(fcpl.getId(), kCreationOrder) < 0) {
      throw std::runtime_error("cannot set up file properties");
    }
    const H5::H5File f(tmp, H5F_ACC_TRUNC, fcpl);
    const H5::Group g = create_group(f, group);
    for (const Column& c : t.columns) {
      const hsize_t n = c.values.size();
      const H5::DataSet ds =
          g.createDataSet(c.name, H5::PredType::IEEE_F64LE, H5::DataSpace(1, &n));
      if (n > 0) ds.write(c.values.data(), H5::PredType::NATIVE_DOUBLE);
      write_string_attr(ds, "unit", c.unit);
    }
    for (const auto& [key, value] : t.attributes) write_string_attr(g, key, value);
  } catch (const H5::Exception& e) {
    remove_quietly(tmp);
    throw std::runtime_error(fmt::format("write_hdf5: cannot write '{}': {} failed: {}", path,
                                         e.getFuncName(), e.getDetailMsg()));
  } catch (const std::runtime_error& e) {
    remove_quietly(tmp);
    throw std::runtime_error(fmt::format("write_hdf5: cannot write '{}': {}", path, e.what()));
  } catch (...) {
    remove_quietly(tmp);
    throw;
  }
  publish_file(tmp, path, "write_hdf5");
}

Table read_hdf5(const std::string& path, const std::string& group) {
  const QuietHdf5Errors quiet;
  try {
    return read_table_file(path, group);
  } catch (const H5::Exception& e) {
    throw std::runtime_error(
        fmt::format("read_hdf5: '{}': {} failed: {}", path, e.getFuncName(), e.getDetailMsg()));
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("read_hdf5: '{}': {}", path, e.what()));
  }
}

bool write_plot(const Table& t, const PlotSpec& spec, const std::string& png_or_svg_path) {
  return write_panels(t, {spec}, png_or_svg_path);
}

bool write_panels(const Table& t, const std::vector<PlotSpec>& panels,
                  const std::string& png_or_svg_path, const std::string& title) {
  std::string ext = fs::path(png_or_svg_path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (panels.empty()) throw std::invalid_argument("write_plot: no panel to plot");
  // Small multiples: up to three panels a row, each as large as a lone plot would be wide.
  const std::size_t columns = std::min<std::size_t>(panels.size(), 3);
  const std::size_t rows = (panels.size() + columns - 1) / columns;
  const int width = panels.size() == 1 ? 1000 : static_cast<int>(520 * columns);
  const int height =
      panels.size() == 1 ? 700 : static_cast<int>(420 * rows + (title.empty() ? 0 : 40));
  std::string terminal;
  if (ext == ".png") {
    terminal = fmt::format("pngcairo size {},{} noenhanced", width, height);
  } else if (ext == ".svg") {
    terminal = fmt::format("svg size {},{} noenhanced background rgb 'white'", width, height);
  } else {
    throw std::invalid_argument("write_plot: '" + png_or_svg_path + "' is neither .png nor .svg");
  }
  for (const PlotSpec& spec : panels)
    if (spec.series.empty() && spec.series_y2.empty())
      throw std::invalid_argument("write_plot: no series to plot");
  check_lengths(t, "write_plot");

  // Only the columns in use go to the data file; map each to its 1-based gnuplot column.
  std::vector<const Column*> used;
  auto index_of = [&](const std::string& name) {
    for (std::size_t k = 0; k < used.size(); ++k) {
      if (used[k]->name == name) return k + 1;
    }
    const auto it = std::find_if(t.columns.begin(), t.columns.end(),
                                 [&](const Column& c) { return c.name == name; });
    if (it == t.columns.end()) {
      throw std::invalid_argument("write_plot: no column '" + name + "'");
    }
    used.push_back(&*it);
    return used.size();
  };
  // Each measured series its own marker as well as its colour (a grey print, colour-blind
  // readers): filled circle, square, triangles up and down, diamond, pentagon.
  constexpr int kMarkers[] = {7, 5, 9, 11, 13, 15};
  // The plot commands of each panel, built before any file is written (unknown columns throw).
  std::vector<std::vector<std::string>> panel_plots;
  for (const PlotSpec& spec : panels) {
    std::vector<std::string> plots;
    std::size_t measured = 0;
    auto marker = [&](const PlotSeries& s) {
      if (s.point_type > 0) return fmt::format("pt {} ps 2.5", s.point_type);
      const std::size_t k = s.colour > 0 ? static_cast<std::size_t>(s.colour - 1) : measured;
      ++measured;
      return fmt::format("pt {} ps 1.2", kMarkers[k % std::size(kMarkers)]);
    };
    auto add = [&](const std::vector<PlotSeries>& series, const char* axes) {
      for (const PlotSeries& s : series) {
        const std::size_t x = index_of(s.x_column);
        const std::size_t y = index_of(s.y_column);
        const std::string colour = s.colour > 0 ? fmt::format(" lc {}", s.colour) : "";
        const std::string name =
            s.keyed ? "title " + gp_quote(s.title.empty() ? s.y_column : s.title) : "notitle";
        if (const auto bars = spec.intervals.find(s.y_column); bars != spec.intervals.end()) {
          const std::size_t lo = index_of(bars->second.low_column),
                            hi = index_of(bars->second.high_column);
          plots.push_back(fmt::format("using {}:{}:{}:{} with yerrorbars {}{} {} axes {}", x, y, lo,
                                      hi, marker(s), colour, name, axes));
          continue;
        }
        plots.push_back(fmt::format("using {}:{} with {}{} {} axes {}", x, y,
                                    s.points ? "points " + marker(s) : std::string("lines lw 1.5"),
                                    colour, name, axes));
      }
    };
    add(spec.series, "x1y1");
    add(spec.series_y2, "x1y2");
    panel_plots.push_back(std::move(plots));
  }

  const std::string gnuplot = find_on_path("gnuplot");
  if (gnuplot.empty()) {
    static std::atomic<bool> said{false};
    if (!said.exchange(true))
      spdlog::warn("no plots: gnuplot is not on PATH (apt-get install gnuplot-nox)");
    return false;
  }

  const fs::path base = unique_temp_path((fs::temp_directory_path() / "rockcut_plot").string());
  const std::string data = base.string() + ".dat";
  const std::string script = base.string() + ".gp";
  const std::string log = base.string() + ".log";
  std::string why;
  const std::string out_tmp = unique_temp_path(png_or_svg_path);
  bool ok = false;
  try {
    {
      FileWriter out(data, "write_plot");
      fmt::memory_buffer buf;
      write_rows(out, buf, used, t.rows(), ' ');
      out.close();
    }
    {
      FileWriter out(script, "write_plot");
      fmt::memory_buffer buf;
      auto line = [&](const std::string& s) {
        buf.append(s);
        buf.push_back('\n');
      };
      line("set terminal " + terminal);
      line("set output " + gp_quote(out_tmp));
      if (panels.size() > 1)
        line(fmt::format("set multiplot layout {},{}{}", rows, columns,
                         title.empty() ? "" : " title " + gp_quote(title)));
      for (std::size_t p = 0; p < panels.size(); ++p) {
        const PlotSpec& spec = panels[p];
        line(spec.title.empty() ? "unset title" : "set title " + gp_quote(spec.title));
        line("set xlabel " + gp_quote(spec.x_label));
        if (spec.x_tics.empty()) {
          line("set xtics autofreq");
          line("set autoscale x");
        } else {
          std::string tics;
          for (const auto& [x, name] : spec.x_tics)
            tics += fmt::format("{}{} {}", tics.empty() ? "" : ", ", gp_quote(name), x);
          line("set xtics (" + tics + ")");
          line(fmt::format("set xrange [{}:{}]", spec.x_tics.front().first - 0.5,
                           spec.x_tics.back().first + 0.5));
        }
        line("set ylabel " + gp_quote(spec.y_label));
        line("set grid");
        // The legend beside the data, never over it; under it in a grid of small panels.
        line(panels.size() > 1 ? "set key outside bottom center horizontal"
                               : "set key outside right top");
        if (!spec.series_y2.empty()) {
          line("set y2label " + gp_quote(spec.y2_label));
          line("set ytics nomirror");
          line("set y2tics");
        } else {
          line("unset y2label");
          line("set ytics mirror");
          line("unset y2tics");
        }
        std::string plot = "plot ";
        for (std::size_t k = 0; k < panel_plots[p].size(); ++k) {
          plot += (k == 0 ? "" : ", ") + gp_quote(data) + " " + panel_plots[p][k];
        }
        line(plot);
      }
      if (panels.size() > 1) line("unset multiplot");
      line("set output");  // closes the file so it is complete before gnuplot exits
      out.write(buf);
      out.close();
    }
    std::error_code ec;
    ok = run_program(gnuplot, script, log) && fs::file_size(out_tmp, ec) > 0 && !ec;
    if (!ok) why = gnuplot_error(log);
  } catch (const std::runtime_error& e) {
    ok = false;  // temp files could not be written: same as a failed plot
    why = e.what();
  }
  remove_quietly(data);
  remove_quietly(script);
  remove_quietly(log);
  if (!ok) {
    remove_quietly(out_tmp);
    spdlog::warn("plot {} not drawn: {}", png_or_svg_path, why.empty() ? "gnuplot failed" : why);
    return false;
  }
  std::error_code ec;
  fs::rename(out_tmp, png_or_svg_path, ec);
  if (ec) remove_quietly(out_tmp);
  return !ec;
}

}  // namespace rockcut
