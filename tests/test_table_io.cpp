#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/table_io.h"
#include "tests/support.h"

namespace rockcut {
namespace {

namespace fs = std::filesystem;

using TableIoTest = testing_support::ScratchDirTest;

// Column names are deliberately not in alphabetical order, to check order is kept.
Table sample_table() {
  Table t;
  const double inf = std::numeric_limits<double>::infinity();
  t.columns.push_back({"time", "s", {0.0, 0.1, 0.2, 1.0 / 3.0, 1e-300, 12345.678901234567}});
  t.columns.push_back({"force",
                       "N",
                       {-0.0, 2.0, -inf, inf, std::numeric_limits<double>::max(),
                        std::numeric_limits<double>::denorm_min()}});
  t.columns.push_back(
      {"alpha", "", {std::numbers::pi, std::numbers::e, 1e300, -1e-17, 5.0, 0.30000000000000004}});
  t.attributes["case"] = "rake 15 deg";
  t.attributes["commit"] = "abc123-dirty";
  t.attributes["empty"] = "";
  return t;
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

void expect_same_columns(const Table& a, const Table& b) {
  ASSERT_EQ(a.columns.size(), b.columns.size());
  for (std::size_t c = 0; c < a.columns.size(); ++c) {
    EXPECT_EQ(a.columns[c].name, b.columns[c].name);
    EXPECT_EQ(a.columns[c].unit, b.columns[c].unit);
    ASSERT_EQ(a.columns[c].values.size(), b.columns[c].values.size());
    for (std::size_t r = 0; r < a.columns[c].values.size(); ++r) {
      EXPECT_EQ(bits(a.columns[c].values[r]), bits(b.columns[c].values[r]))
          << a.columns[c].name << "[" << r << "]";
    }
  }
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, sep)) out.push_back(field);
  return out;
}

TEST_F(TableIoTest, RowsAndCol) {
  const Table t = sample_table();
  EXPECT_EQ(t.rows(), 6u);
  EXPECT_EQ(t.col("force").unit, "N");
  EXPECT_THROW(t.col("nope"), std::out_of_range);
  EXPECT_EQ(Table{}.rows(), 0u);
}

TEST_F(TableIoTest, CsvRoundTripIsExact) {
  const Table t = sample_table();
  const std::string path = file("t.csv");
  write_csv(t, path);
  EXPECT_EQ(files_in_dir(), 1u);  // the temp file is gone

  std::ifstream in(path);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "time [s],force [N],alpha");
  Table back;
  for (const Column& c : t.columns) back.columns.push_back({c.name, c.unit, {}});
  while (std::getline(in, line)) {
    const auto fields = split(line, ',');
    ASSERT_EQ(fields.size(), t.columns.size()) << line;
    for (std::size_t c = 0; c < fields.size(); ++c) {
      back.columns[c].values.push_back(std::strtod(fields[c].c_str(), nullptr));
    }
  }
  expect_same_columns(t, back);
}

TEST_F(TableIoTest, CsvQuotesAwkwardHeaders) {
  Table t;
  t.columns.push_back({"a,b", "", {1.0}});
  t.columns.push_back({"say \"hi\"", "m", {2.0}});
  const std::string path = file("q.csv");
  write_csv(t, path);
  const std::string text = testing_support::read_text(path);
  EXPECT_EQ(text, "\"a,b\",\"say \"\"hi\"\" [m]\"\n1,2\n");
}

TEST_F(TableIoTest, CsvNanReadsBack) {
  Table t;
  t.columns.push_back({"x", "", {std::nan(""), 1.5}});
  write_csv(t, file("nan.csv"));
  std::ifstream in(file("nan.csv"));
  std::string header, first, second;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_TRUE(std::isnan(std::strtod(first.c_str(), nullptr))) << first;
  EXPECT_EQ(second, "1.5");
}

TEST_F(TableIoTest, ReadCsvReadsWhatWriteCsvWrites) {
  const Table t = sample_table();
  write_csv(t, file("t.csv"));
  const Table back = read_csv(file("t.csv"));
  expect_same_columns(t, back);
  ASSERT_EQ(back.columns.size(), 3u);
  EXPECT_EQ(back.columns[1].name, "force");
  EXPECT_EQ(back.columns[1].unit, "N");
  EXPECT_EQ(back.columns[2].unit, "");
}

TEST_F(TableIoTest, ReadCsvNamesTheLineOfABadField) {
  std::ofstream(file("bad.csv")) << "conf_mpa,peak_mpa\n0,71\n5,12x\n";
  try {
    read_csv(file("bad.csv"));
    FAIL() << "a bad field was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3: column 'peak_mpa': '12x'"), std::string::npos)
        << e.what();
  }
  std::ofstream(file("ragged.csv")) << "a,b\n1,2,3\n";
  EXPECT_THROW(read_csv(file("ragged.csv")), std::runtime_error);
  EXPECT_THROW(read_csv(file("missing.csv")), std::runtime_error);
}

TEST_F(TableIoTest, RaggedTableIsRejected) {
  Table t = sample_table();
  t.columns[1].values.pop_back();
  EXPECT_THROW(write_csv(t, file("r.csv")), std::invalid_argument);
  EXPECT_THROW(write_hdf5(t, file("r.h5")), std::invalid_argument);
  EXPECT_EQ(files_in_dir(), 0u);
}

TEST_F(TableIoTest, Hdf5RoundTripAtRoot) {
  const Table t = sample_table();
  const std::string path = file("t.h5");
  write_hdf5(t, path);
  EXPECT_EQ(files_in_dir(), 1u);
  const Table back = read_hdf5(path);
  expect_same_columns(t, back);
  EXPECT_EQ(back.attributes, t.attributes);
}

TEST_F(TableIoTest, Hdf5RoundTripInNestedGroup) {
  const Table t = sample_table();
  const std::string path = file("nested.h5");
  write_hdf5(t, path, "/curves/cut 1");
  const Table back = read_hdf5(path, "/curves/cut 1");
  expect_same_columns(t, back);
  EXPECT_EQ(back.attributes, t.attributes);
  // The root holds only the parent group: no columns, no attributes.
  const Table root = read_hdf5(path);
  EXPECT_TRUE(root.columns.empty());
  EXPECT_TRUE(root.attributes.empty());
}

TEST_F(TableIoTest, Hdf5EmptyTables) {
  Table zero_rows;
  zero_rows.columns.push_back({"t", "s", {}});
  zero_rows.columns.push_back({"f", "N", {}});
  write_hdf5(zero_rows, file("zero_rows.h5"));
  const Table back = read_hdf5(file("zero_rows.h5"));
  expect_same_columns(zero_rows, back);
  EXPECT_EQ(back.rows(), 0u);

  write_hdf5(Table{}, file("nothing.h5"), "/g");
  const Table none = read_hdf5(file("nothing.h5"), "/g");
  EXPECT_TRUE(none.columns.empty());
  EXPECT_TRUE(none.attributes.empty());
}

TEST_F(TableIoTest, Hdf5RejectsBadColumnNames) {
  Table t;
  t.columns.push_back({"a/b", "", {1.0}});
  EXPECT_THROW(write_hdf5(t, file("bad.h5")), std::invalid_argument);
  t.columns = {{"x", "", {1.0}}, {"x", "", {2.0}}};
  EXPECT_THROW(write_hdf5(t, file("bad.h5")), std::invalid_argument);
  EXPECT_EQ(files_in_dir(), 0u);
}

TEST_F(TableIoTest, ReadHdf5ErrorsNameTheFile) {
  const std::string missing = file("missing.h5");
  try {
    read_hdf5(missing);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string path = file("t.h5");
  write_hdf5(sample_table(), path);
  try {
    read_hdf5(path, "/no/such/group");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/no/such/group"), std::string::npos) << e.what();
  }
}

bool have_gnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

PlotSpec sample_spec() {
  PlotSpec spec;
  spec.title = "Cutting force, rake 15\xc2\xb0 (it's F_c)";
  spec.x_label = "time [s]";
  spec.y_label = "force [N]";
  spec.series = {{"time", "force", "F_c"}};
  return spec;
}

Table plottable_table() {
  Table t;
  Column time{"time", "s", {}}, force{"force", "N", {}}, alpha{"alpha", "", {}};
  for (int k = 0; k < 200; ++k) {
    time.values.push_back(1e-4 * k);
    force.values.push_back(1e3 * std::sin(0.1 * k));
    alpha.values.push_back(std::cos(0.05 * k));
  }
  t.columns = {time, force, alpha};
  return t;
}

TEST_F(TableIoTest, WritePlotPng) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  const std::string path = file("plot.png");
  ASSERT_TRUE(write_plot(plottable_table(), sample_spec(), path));
  ASSERT_TRUE(fs::exists(path));
  EXPECT_GT(fs::file_size(path), 1000u);
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(files_in_dir(), 1u);
}

TEST_F(TableIoTest, WritePlotSvgWithSecondAxis) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  PlotSpec spec = sample_spec();
  spec.y2_label = "alpha";
  spec.series_y2 = {{"time", "alpha", ""}};
  const std::string path = file("plot.SVG");
  ASSERT_TRUE(write_plot(plottable_table(), spec, path));
  const std::string text = testing_support::read_text(path);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("F_c"), std::string::npos);  // noenhanced: no subscript markup
}

TEST_F(TableIoTest, WritePlotRejectsBadSpec) {
  EXPECT_THROW(write_plot(plottable_table(), sample_spec(), file("p.pdf")), std::invalid_argument);
  PlotSpec spec = sample_spec();
  spec.series[0].y_column = "nope";
  EXPECT_THROW(write_plot(plottable_table(), spec, file("p.png")), std::invalid_argument);
  EXPECT_THROW(write_plot(plottable_table(), PlotSpec{}, file("p.png")), std::invalid_argument);
}

TEST_F(TableIoTest, WritePlotWithoutGnuplotReturnsFalse) {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ::setenv("PATH", dir_.c_str(), 1);  // an empty directory: no gnuplot there
  const bool ok = write_plot(plottable_table(), sample_spec(), file("p.png"));
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_FALSE(ok);
  EXPECT_FALSE(fs::exists(file("p.png")));
}

// A cell is a number only when all of it is: what read_csv and `rockcut compare` accept.
TEST(TableIo, ParseNumberTakesWholeCellsOnly) {
  EXPECT_EQ(parse_number("304"), 304.0);
  EXPECT_EQ(parse_number("-1.5e3"), -1500.0);
  EXPECT_FALSE(parse_number(""));
  EXPECT_FALSE(parse_number("12 MPa"));
  EXPECT_FALSE(parse_number("sharp"));
}

}  // namespace
}  // namespace rockcut
