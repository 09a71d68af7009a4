// `rockcut report`'s index.html: one self-contained page (inline SVG plots, HTML tables,
// the study file, the command that reproduces each section, the provenance), readable
// offline in any browser. Links only to files inside the report folder.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace rockcut {

struct HtmlSection {
  std::string title;
  std::string command;                 // reproduces the section
  std::string note;                    // the summary's own note, if any
  nlohmann::ordered_json table;        // rows (objects); empty = nothing to summarise
  nlohmann::ordered_json comparison;   // a second table (against the laboratory), may be empty
  std::string csv;                     // the table's CSV, relative to the report folder
  std::vector<std::string> svg_files;  // plots to inline
};

struct HtmlReport {
  std::string title;
  nlohmann::ordered_json jobs;                                  // database_status rows
  std::vector<std::pair<std::string, std::string>> provenance;  // label, value
  std::string study_name, study_text;                           // the study file as run
  std::vector<HtmlSection> sections;
};

// The SVG element of a gnuplot .svg file, ready to inline: its XML prolog and DOCTYPE
// dropped. Throws std::runtime_error naming the file when it has no <svg> element.
std::string inline_svg(const std::string& svg_path);

// A table of records (objects; keys of the first row first, then any others): numbers to 4
// significant digits, null as empty, nested values as JSON.
std::string html_table(const nlohmann::ordered_json& rows);

std::string render_html(const HtmlReport& report);

}  // namespace rockcut
