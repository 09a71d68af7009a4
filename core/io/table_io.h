// A small column table for curves and signals, with CSV, HDF5 and gnuplot output.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rockcut {

struct Column {
  std::string name;
  std::string unit;  // free text, e.g. "N" or "m/s"; empty for dimensionless
  std::vector<double> values;
};

struct Table {
  std::vector<Column> columns;  // all of the same length
  std::map<std::string, std::string> attributes;
  // Length of the first column (0 without columns).
  std::size_t rows() const;
  // Throws std::out_of_range naming `name` when there is no such column.
  const Column& col(const std::string& name) const;
};

// Writers throw std::invalid_argument for a table whose columns differ in length, and
// std::runtime_error naming the file on I/O failure. All of them write a temporary file
// beside the target and rename() it into place, so readers never see a partial file.

// Header "name [unit]" (just "name" when unit is empty); fields with a comma, quote or
// newline are quoted as in RFC 4180. Numbers are the shortest text that reads back to the
// same double. Attributes are not written: plain CSV has no place for them.
void write_csv(const Table& t, const std::string& path);

// Reads a numeric CSV table: a header row of names ("name [unit]" gives the unit; RFC 4180
// quoting), then rows of numbers (an empty field or "nan" reads as NaN). Throws
// std::runtime_error naming the file and line for a missing file, a ragged row or a field
// that is not a number.
Table read_csv(const std::string& path);
// A CSV cell as a number: the whole text must be one (strtod's syntax); empty or
// trailing text gives nullopt.
std::optional<double> parse_number(const std::string& text);

// A CSV table of text (mixed columns: a reference table's names and numbers): the header,
// then each record's fields and its line in the file (for messages). Throws
// std::runtime_error naming the file and line for a missing file or a ragged row.
struct TextTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;
};
TextTable read_csv_text(const std::string& path);

// Replaces the whole file at `path`. `group` ("/" or e.g. "/curves/cut1", created with its
// parents) holds one 1-D float64 dataset per column, with a string attribute "unit", in
// column order (link creation order is tracked), and the table attributes as string
// attributes. Column names must be non-empty and free of '/'.
void write_hdf5(const Table& t, const std::string& path, const std::string& group = "/");

// Reads every 1-D numeric dataset of `group` as a column, in creation order when the file
// tracks it (ours do), else in name order, and every string attribute of the group.
// Throws std::runtime_error naming the file on any problem.
Table read_hdf5(const std::string& path, const std::string& group = "/");

struct PlotSeries {
  std::string x_column;
  std::string y_column;
  std::string title;    // legend entry; empty = the y column's name
  bool points = false;  // markers (measurements) instead of a line (curves, fits)
  int colour = 0;       // gnuplot line type whose colour to use; 0 = the next in turn
  bool keyed = true;    // has a legend entry (a curve drawn through error bars needs none)
  int point_type = 0;   // gnuplot's pt for a points series; 0 = a marker chosen by the colour
};

// Error bars of a points series: the columns of each point's low and high end (e.g. the
// 95 % interval of a mean over replicates).
struct PlotInterval {
  std::string low_column, high_column;
};

struct PlotSpec {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::string y2_label;  // right-hand axis, used when series_y2 is not empty
  std::vector<PlotSeries> series_y2;
  std::map<std::string, PlotInterval> intervals;  // y column -> its error bars
  // Named x positions (a categorical axis: x 1, 2, ... labelled); empty: numbers.
  std::vector<std::pair<double, std::string>> x_tics;
};

// Renders with gnuplot, looked up on PATH: ".png" gives pngcairo at 1000x700, ".svg" gives
// svg at 1000x700 (extension case-insensitive). Returns false, without throwing, when
// gnuplot is not installed or fails (a missing plot should not stop a campaign), and says
// why in one warning line; gnuplot's own output never reaches the terminal. Throws
// std::invalid_argument for an unknown extension, no series, or an unknown column.
// Text is drawn literally (gnuplot's "enhanced" markup is off, so "F_c" stays "F_c").
bool write_plot(const Table& t, const PlotSpec& spec, const std::string& png_or_svg_path);

// Small multiples: one panel per spec, up to three a row, in one figure (gnuplot's
// multiplot), with an overall title; one panel is write_plot. Same errors and return.
bool write_panels(const Table& t, const std::vector<PlotSpec>& panels,
                  const std::string& png_or_svg_path, const std::string& title = "");

}  // namespace rockcut
