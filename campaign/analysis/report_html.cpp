#include "campaign/analysis/report_html.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "core/io/xml_escape.h"

namespace rockcut {

namespace {

std::string cell_text(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number_float()) return fmt::format("{:.4g}", v.get<double>());
  return v.dump();
}

// Readable offline: no fonts, scripts or styles from elsewhere.
constexpr const char* kStyle = R"css(
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0; display: block; overflow-x: auto; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: right; white-space: nowrap; }
th { background: #f0f0f0; } td.text { text-align: left; }
code, pre { background: #f6f6f6; } pre { padding: 0.6em; overflow-x: auto; }
figure { margin: 1em 0; } figure svg { max-width: 100%; height: auto; }
nav li { margin: 0.15em 0; } .note { color: #844; }
)css";

}  // namespace

std::string inline_svg(const std::string& svg_path) {
  std::ifstream in(svg_path);
  if (!in) throw std::runtime_error(svg_path + ": cannot read the plot");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t start = text.find("<svg");
  const std::size_t end = text.rfind("</svg>");
  if (start == std::string::npos || end == std::string::npos || end < start)
    throw std::runtime_error(svg_path + ": no <svg> element");
  return text.substr(start, end + 6 - start);
}

std::string html_table(const nlohmann::ordered_json& rows) {
  std::vector<std::string> keys;
  for (const auto& r : rows) {
    if (!r.is_object()) continue;
    for (const auto& [k, v] : r.items())
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  }
  std::string h = "<table>\n<thead><tr>";
  for (const auto& k : keys) h += "<th>" + xml_escape(k) + "</th>";
  h += "</tr></thead>\n<tbody>\n";
  for (const auto& r : rows) {
    if (!r.is_object()) continue;
    h += "<tr>";
    for (const auto& k : keys) {
      const auto it = r.find(k);
      const bool text = it != r.end() && !it->is_number();
      h += text ? "<td class=\"text\">" : "<td>";
      h += it == r.end() ? "" : xml_escape(cell_text(*it));
      h += "</td>";
    }
    h += "</tr>\n";
  }
  return h + "</tbody>\n</table>\n";
}

std::string render_html(const HtmlReport& r) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<title>" + xml_escape(r.title) + "</title>\n<style>" + kStyle +
       "</style>\n</head>\n<body>\n";
  h += "<h1>" + xml_escape(r.title) + "</h1>\n";
  h += "<nav><ul>\n<li><a href=\"#jobs\">Jobs</a></li>\n";
  for (std::size_t i = 0; i < r.sections.size(); ++i)
    h += fmt::format("<li><a href=\"#s{}\">{}</a></li>\n", i + 1, xml_escape(r.sections[i].title));
  h += "<li><a href=\"#study\">Study file</a></li>\n<li><a "
       "href=\"#provenance\">Provenance</a></li>\n</ul></nav>\n";
  h += "<h2 id=\"jobs\">Jobs</h2>\n" + html_table(r.jobs);
  h += "<p>All result rows: <a href=\"tables/results.csv\">tables/results.csv</a>.</p>\n";
  for (std::size_t i = 0; i < r.sections.size(); ++i) {
    const HtmlSection& s = r.sections[i];
    h += fmt::format("<h2 id=\"s{}\">{}</h2>\n", i + 1, xml_escape(s.title));
    h += "<p>Reproduce: <code>" + xml_escape(s.command) + "</code></p>\n";
    if (!s.note.empty()) h += "<p class=\"note\">Note: " + xml_escape(s.note) + "</p>\n";
    for (const auto& svg : s.svg_files) h += "<figure>\n" + inline_svg(svg) + "\n</figure>\n";
    if (s.table.empty()) {
      h += "<p>Nothing to summarise.</p>\n";
    } else {
      h += html_table(s.table);
      if (!s.csv.empty())
        h += "<p>Table: <a href=\"" + xml_escape(s.csv) + "\">" + xml_escape(s.csv) + "</a></p>\n";
    }
    if (!s.comparison.empty()) h += "<p>Against the laboratory:</p>\n" + html_table(s.comparison);
  }
  h += "<h2 id=\"study\">Study file</h2>\n";
  h += "<p>" + xml_escape(r.study_name) + "</p>\n<pre>" + xml_escape(r.study_text) + "</pre>\n";
  h += "<h2 id=\"provenance\">Provenance</h2>\n<table>\n";
  for (const auto& [k, v] : r.provenance)
    h += "<tr><th>" + xml_escape(k) + "</th><td class=\"text\">" + xml_escape(v) + "</td></tr>\n";
  h += "</table>\n</body>\n</html>\n";
  return h;
}

}  // namespace rockcut
