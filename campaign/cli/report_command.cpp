// `rockcut report DB --out DIR`: a report folder of a campaign, one HTML page with every
// plot inline, Markdown, tables as CSV and the commands that made them.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "campaign/analysis/compare.h"
#include "campaign/analysis/report_html.h"
#include "campaign/analysis/summary.h"
#include "campaign/cli/commands.h"
#include "campaign/cli/summary_tables.h"
#include "campaign/output.h"
#include "campaign/query.h"
#include "campaign/store.h"
#include "core/base/data_paths.h"
#include "core/base/version.h"
#include "core/io/file_publish.h"

namespace rockcut::cli {

namespace {

struct ReportArgs {
  std::string db, out, reference;
  std::string format = "table";
};

void write_text(const std::string& path, const std::string& text) {
  write_text_file(path, text, "rockcut report");
}

std::string cell(const Records& r, const char* key) {
  const auto it = r.find(key);
  if (it == r.end() || it->is_null()) return "?";
  return it->is_string() ? it->get<std::string>() : it->dump();
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.starts_with("model name")) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

// The page's head and tail: the study files as run (the file itself when it is still
// there, else the study as the database stored it) and where the numbers come from.
void describe_campaign(const std::string& db, HtmlReport& h) {
  QueryOptions q;
  q.sql = "SELECT name, study_file, study_json FROM campaigns ORDER BY id";
  for (const auto& c : query_database(db, q)) {
    const std::string file =
        c.value("study_file", Records()).is_string() ? c["study_file"].get<std::string>() : "";
    std::string text =
        file.empty() || !std::filesystem::is_regular_file(file) ? "" : read_text_file(file);
    if (text.empty()) text = Records::parse(c["study_json"].get<std::string>()).dump(2) + "\n";
    h.study_name += (h.study_name.empty() ? "" : ", ") + c["name"].get<std::string>() +
                    (file.empty() ? "" : " (" + file + ")");
    h.study_text += text;
  }
  h.provenance.emplace_back("report written by", fmt::format("rockcut {} (commit {}; {})", kVersion,
                                                             git_commit(), kNumerics));
  h.provenance.emplace_back("report machine",
                            fmt::format("{} ({} cores), {}", cpu_model(),
                                        std::thread::hardware_concurrency(), utc_now()));
  h.provenance.emplace_back("physics of this binary", kPhysicsVersion);
  q.sql =
      "SELECT code_version, git_commit, physics_version, build_type, host, COUNT(*) AS jobs, "
      "MIN(started_at) AS first, MAX(finished_at) AS last FROM job_runs "
      "GROUP BY code_version, git_commit, physics_version, build_type, host ORDER BY first";
  for (const auto& r : query_database(db, q))
    h.provenance.emplace_back(
        fmt::format("{} jobs ran", r["jobs"].dump()),
        fmt::format("rockcut {} (commit {}, {}), physics {}, on host {}, {} to {}",
                    cell(r, "code_version"), cell(r, "git_commit"), cell(r, "build_type"),
                    cell(r, "physics_version"), cell(r, "host"), cell(r, "first"),
                    cell(r, "last")));
}

// A self-contained folder: index.html (plots inline) and report.md with the plots, every
// table as CSV, and the commands.
void report(const ReportArgs& a) {
  const OutputFormat f = parse_format(a.format);
  namespace fs = std::filesystem;
  const std::string dir = a.out;
  fs::create_directories(dir + "/tables");
  SummaryOptions o;
  o.plots_dir = dir + "/plots";
  o.lab_data = lab_data_of(default_lab_data());
  Records cut, lab, status;
  try {
    cut = load_cut_rows(a.db);
    lab = load_lab_rows(a.db);
    status = database_status(a.db);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  std::vector<std::pair<std::string, Records>> parts;
  std::vector<std::pair<std::string, std::string>> commands;
  if (!cut.empty()) {
    parts.emplace_back("E-S diagram (groups differing only in wear)", summarize_es(cut, o));
    commands.emplace_back("es", fmt::format("rockcut summary {} --es", a.db));
    parts.emplace_back("Optimal depth of cut", summarize_optimal_doc(cut, o));
    commands.emplace_back("optimal_doc", fmt::format("rockcut summary {} --optimal-doc", a.db));
    for (const char* x :
         {"doc_mm", "confinement_mpa", "back_rake_deg", "side_rake_deg", "wearflat_mm"}) {
      std::set<std::string> seen;
      for (const auto& r : cut) seen.insert(r.value(x, Records()).dump());
      if (seen.size() < 2) continue;
      SummaryOptions fx = o;
      fx.x = x;
      parts.emplace_back(fmt::format("E and M against {}", x), summarize_factor(cut, fx));
      commands.emplace_back(fmt::format("factor_{}", x),
                            fmt::format("rockcut summary {} --x {}", a.db, x));
    }
    parts.emplace_back("Optimal-specific-energy model", summarize_eopt_model(cut, lab, o));
    commands.emplace_back("eopt_model", fmt::format("rockcut summary {} --eopt-model", a.db));
    if (!a.reference.empty()) {
      CompareOptions co;
      co.reference = a.reference;
      co.plots_dir = dir + "/plots";
      Comparison c;
      try {
        c = compare_with_reference(cut, co);
      } catch (const std::exception& e) {
        throw UsageError(e.what());
      }
      Records s;
      s["table"] = c.rows;
      s["plots"] = c.plots;
      if (c.rows.empty())
        s["note"] = fmt::format("no point of the campaign matches {}", a.reference);
      parts.emplace_back(fmt::format("Model against the reference ({})", a.reference), s);
      commands.emplace_back("compare",
                            fmt::format("rockcut compare {} --reference {}", a.db, a.reference));
    }
  }
  if (!lab.empty()) {
    parts.emplace_back("Mohr-Coulomb envelope of the synthetic rock beside the laboratory's",
                       summarize_envelope(lab, o));
    commands.emplace_back("envelope", fmt::format("rockcut summary {} --envelope", a.db));
  }
  std::string md = fmt::format("# Campaign report: {}\n\n", a.db);
  md += "## Jobs\n\n```\n" + format_records(status, OutputFormat::Table) + "```\n\n";
  write_text(dir + "/tables/results.csv",
             format_records(cut.empty() ? lab : cut, OutputFormat::Csv));
  md += "All result rows: [tables/results.csv](tables/results.csv) (`rockcut query " + a.db +
        " --format csv`).\n\n";
  HtmlReport html;
  html.title = fmt::format("Campaign report: {}", a.db);
  html.jobs = status;
  describe_campaign(a.db, html);
  Records index = Records::array();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const auto& [title, s] = parts[i];
    const std::string name = commands[i].first;
    const std::string csv = "tables/" + name + ".csv";
    const Records& t = main_table(s);
    write_text(dir + "/" + csv, t.empty() ? "" : format_records(t, OutputFormat::Csv));
    md += fmt::format("## {}\n\n`{}`\n\n", title, commands[i].second);
    if (s.contains("note")) md += "Note: " + s["note"].get<std::string>() + "\n\n";
    md += t.empty() ? "Nothing to summarise.\n\n"
                    : "```\n" + format_records(t, OutputFormat::Table) + "```\n\n";
    md += fmt::format("Table: [{}]({})\n\n", csv, csv);
    if (s.contains("comparison") && !s["comparison"].empty()) {
      const std::string cmp = "tables/" + name + "_vs_lab.csv";
      write_text(dir + "/" + cmp, format_records(s["comparison"], OutputFormat::Csv));
      md += "Against the laboratory:\n\n```\n" +
            format_records(s["comparison"], OutputFormat::Table) + "```\n\n";
      md += fmt::format("Table: [{}]({})\n\n", cmp, cmp);
    }
    HtmlSection hs{title,
                   commands[i].second,
                   s.value("note", ""),
                   t,
                   s.value("comparison", Records::array()),
                   csv,
                   {}};
    for (const auto& p : s.value("plots", Records::array())) {
      const std::string rel = fs::relative(p.get<std::string>(), dir).string();
      if (rel.ends_with(".png")) md += fmt::format("![{}]({})\n\n", title, rel);
      if (rel.ends_with(".svg")) hs.svg_files.push_back(p.get<std::string>());
    }
    html.sections.push_back(std::move(hs));
    index.push_back({{"section", title},
                     {"table", dir + "/" + csv},
                     {"plots", s.value("plots", Records::array())}});
  }
  write_text(dir + "/report.md", md);
  write_text(dir + "/index.html", render_html(html));
  Records out;
  out["report"] = dir + "/report.md";
  out["html"] = dir + "/index.html";
  out["sections"] = index;
  if (f == OutputFormat::Json)
    print_records(out, f);
  else
    fmt::print("report: {}/index.html and report.md ({} sections)\n", dir, parts.size());
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto r = std::make_shared<ReportArgs>();
  CLI::App* rc =
      app.add_subcommand("report", "a report folder: Markdown with plots, tables as CSV, commands");
  rc->add_option("db", r->db, "campaign database")->required();
  rc->add_option("--out", r->out, "report folder")->required();
  rc->add_option(
      "--reference", r->reference,
      "a reference table (Appendix-C columns): adds the model against it, as rockcut compare");
  rc->add_option("--format", r->format, "table | json")->capture_default_str();
  rc->callback([r] { report(*r); });
}

}  // namespace rockcut::cli
