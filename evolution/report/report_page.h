// The report as one HTML file that opens offline: the page's markup, style
// and script (evolution/report/web/) and the plotting library uPlot
// (inlined from npm at build time, see docs/report.md) with the run's data
// as embedded JSON and the lineage as inline SVG. Nothing is fetched from
// the network; only videos stay separate files, referenced by a path
// relative to the report.
#pragma once

#include <string>

#include "evolution/report/compare_model.h"
#include "evolution/report/report_model.h"

namespace rv::evo {

struct PageOptions {
  // Prefix that turns a path relative to the run directory into one
  // relative to the report ("" when the report sits in the run directory).
  std::string media_prefix;
  std::string media_suffix;   // appended to every video's address ("?token=..." when served)
  std::string lineage_svg;    // the <svg> element, or "" with lineage_error
  std::string lineage_error;
};

std::string report_page(const RunReport& r, const PageOptions& options);

// The comparison page (web/compare.html) of `report --compare`.
std::string compare_page(const RunComparison& c);

// The page as the feedback server's admin gets it (GET /admin/report): read
// fresh from the run, the lineage laid out, every rendered video
// (individuals/<id>/video_<k>.webm) addressed through the server's
// /media/<id>/<file> route with the admin's `token`.
std::string served_report_page(const std::string& run_dir, const std::string& token);

// `text` made safe inside <script type="application/json">: every '<' is
// written as \u003c (only JSON strings hold one).
std::string script_safe_json(const std::string& text);

}  // namespace rv::evo
