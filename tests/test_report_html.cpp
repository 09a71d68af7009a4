// index.html's pieces: escaping, tables of records, plots inlined from gnuplot's SVG.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "campaign/analysis/report_html.h"
#include "core/io/xml_escape.h"

namespace rockcut {
namespace {

TEST(ReportHtml, EscapesMarkupInTextAndAttributes) {
  EXPECT_EQ(xml_escape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
}

TEST(ReportHtml, ATableHasEveryKeyOfEveryRowOnce) {
  const auto rows = nlohmann::ordered_json::parse(
      R"([{"group": "sharp", "e_mpa": 123.456789, "ok": true}, {"group": "<worn>", "n": 3, "ok": false}])");
  const std::string h = html_table(rows);
  EXPECT_NE(h.find("<th>group</th><th>e_mpa</th><th>ok</th><th>n</th>"), std::string::npos) << h;
  EXPECT_NE(h.find(">123.5<"), std::string::npos) << "4 significant digits";
  EXPECT_NE(h.find("&lt;worn&gt;"), std::string::npos);
  EXPECT_NE(h.find(">yes<"), std::string::npos);
  EXPECT_EQ(h.find("<worn>"), std::string::npos);
}

TEST(ReportHtml, AnSvgPlotIsInlinedWithoutItsProlog) {
  const auto path = std::filesystem::temp_directory_path() / "rockcut_test_plot.svg";
  {
    std::ofstream o(path);
    o << "<?xml version=\"1.0\"?>\n<!DOCTYPE svg PUBLIC \"-//W3C//DTD SVG 1.1//EN\">\n"
         "<svg width=\"10\" height=\"10\"><circle r=\"1\"/></svg>\n";
  }
  EXPECT_EQ(inline_svg(path.string()), "<svg width=\"10\" height=\"10\"><circle r=\"1\"/></svg>");
  {
    std::ofstream o(path);
    o << "not a plot";
  }
  EXPECT_THROW(inline_svg(path.string()), std::runtime_error);
  std::filesystem::remove(path);
}

TEST(ReportHtml, ThePageLinksNothingOutsideItsFolder) {
  HtmlReport r;
  r.title = "t";
  r.jobs = nlohmann::ordered_json::array();
  r.sections.push_back({"E-S",
                        "rockcut summary x.db --es",
                        "",
                        nlohmann::ordered_json::array(),
                        {},
                        "tables/es.csv",
                        {}});
  const std::string h = render_html(r);
  EXPECT_EQ(h.find("http"), std::string::npos) << "no fonts, scripts or styles from elsewhere";
  EXPECT_NE(h.find("<h2 id=\"s1\">E-S</h2>"), std::string::npos);
  EXPECT_NE(h.find("Nothing to summarise"), std::string::npos);
}

}  // namespace
}  // namespace rockcut
