#include "evolution/report/report_page.h"

#include <cctype>
#include <stdexcept>
#include <string_view>

#include "compiler/support/embedded_file.h"
#include "evolution/report/lineage_graph.h"
#include "evolution/report/report_json.h"

namespace rv::evo {

std::span<const EmbeddedFile> embedded_report_web();  // generated from evolution/report/web/

namespace {

std::string_view web_file(std::string_view name) {
  for (const EmbeddedFile& f : embedded_report_web()) {
    if (f.name == name) return f.text;
  }
  throw std::logic_error("report page: no embedded file " + std::string(name));
}

void replace(std::string& page, std::string_view mark, std::string_view with) {
  std::size_t at = page.find(mark);
  if (at == std::string::npos) throw std::logic_error("report page: no mark " + std::string(mark));
  page.replace(at, mark.size(), with);
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string fmt_title(const RunComparison& c) {
  return "revolvec comparison: " + std::to_string(c.runs.size()) + " runs";
}

}  // namespace

std::string script_safe_json(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

std::string report_page(const RunReport& r, const PageOptions& options) {
  nlohmann::json data = to_json(r);
  data["media_prefix"] = options.media_prefix;
  data["media_suffix"] = options.media_suffix;
  data["lineage_error"] = options.lineage_error;
  // Marks are filled from the last in the page to the first, so text put in
  // (a program holding a mark's spelling) is never mistaken for a later mark.
  std::string page(web_file("report.html"));
  replace(page, "/*rv:script*/", std::string(web_file("uPlot.iife.min.js")) + "\n" + std::string(web_file("report.js")));
  replace(page, "/*rv:data*/", script_safe_json(data.dump()));
  std::string lineage = options.lineage_svg.empty()
                            ? "<p class=\"gap\">No lineage graph: " + html_escape(options.lineage_error) + "</p>"
                            : options.lineage_svg;
  replace(page, "<!--rv:lineage-->", lineage);
  replace(page, "/*rv:style*/", std::string(web_file("uPlot.min.css")) + "\n" + std::string(web_file("report.css")));
  replace(page, "<!--rv:title-->", html_escape("revolvec report: " + r.overview.run));
  return page;
}

std::string compare_page(const RunComparison& c) {
  std::string page(web_file("compare.html"));
  replace(page, "/*rv:script*/", std::string(web_file("uPlot.iife.min.js")) + "\n" + std::string(web_file("compare.js")));
  replace(page, "/*rv:data*/", script_safe_json(to_json(c).dump()));
  replace(page, "/*rv:style*/", std::string(web_file("uPlot.min.css")) + "\n" + std::string(web_file("report.css")));
  replace(page, "<!--rv:title-->", html_escape(fmt_title(c)));
  return page;
}

std::string served_report_page(const std::string& run_dir, const std::string& token) {
  RunReport r = read_report(run_dir);
  for (ReportIndividual& i : r.individuals) {
    std::string here = "individuals/" + std::to_string(i.ind.id) + "/";
    for (ReportVideo& v : i.videos) {
      if (v.path.starts_with(here)) v.path = std::to_string(i.ind.id) + "/" + v.path.substr(here.size());
    }
  }
  LineageSvg lineage = lineage_svg(r);
  std::string query;
  for (char c : token) query += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? std::string(1, c) : "";
  return report_page(r, PageOptions{"/media/", "?token=" + query, lineage.svg, lineage.error});
}

}  // namespace rv::evo
