// `revolvec report RUN [-o FILE.html] [--copy-media]`: one self-contained
// HTML file showing a run; `revolvec report RUN1 RUN2 ... --compare [-o
// FILE.html]`: several runs side by side (evolution/report/, docs/report.md).
#include <fmt/format.h>

#include <chrono>
#include <filesystem>

#include "cli/report_commands.h"
#include "evolution/report/compare_model.h"
#include "evolution/report/lineage_graph.h"
#include "evolution/report/report_model.h"
#include "evolution/report/report_page.h"
#include "evolution/run/run_dir.h"

namespace rv::cli {

namespace {

namespace fs = std::filesystem;
using namespace rv::evo;

std::string with_slash(const std::string& p) { return p.empty() || p == "." ? "" : p + "/"; }

// Copies every video on disk into MEDIA/<its path in the run>; returns how many.
int copy_media(const RunReport& r, const fs::path& media) {
  int copied = 0;
  for (const ReportIndividual& i : r.individuals) {
    for (const ReportVideo& v : i.videos) {
      if (!v.exists) continue;
      fs::path to = media / v.path;
      fs::create_directories(to.parent_path());
      fs::copy_file(fs::path(r.overview.run) / v.path, to, fs::copy_options::overwrite_existing);
      ++copied;
    }
  }
  return copied;
}

int compare(const ReportArgs& args) {
  std::vector<RunReport> reports;
  for (const std::string& run : args.runs) reports.push_back(read_report(run));
  RunComparison c = compare_runs(reports);
  std::string out = args.output.value_or("compare.html");
  std::string page = compare_page(c);
  write_file_atomic(out, page);
  fmt::print("wrote {} ({} runs, {} methods, {:.0f} kB)\n", out, c.runs.size(), c.methods.size(),
             static_cast<double>(page.size()) / 1024.0);
  return 0;
}

int single(const ReportArgs& args, std::chrono::steady_clock::time_point start) {
  const std::string& run = args.runs.front();
  RunReport r = read_report(run);
  fs::path out = args.output ? fs::path(*args.output) : fs::path(run) / "report.html";
  fs::path out_dir = fs::absolute(out).parent_path();
  PageOptions o;
  if (args.copy_media) {
    std::string media = out.stem().string() + "_media";
    int n = copy_media(r, out_dir / media);
    o.media_prefix = media + "/";
    fmt::print(stderr, "report: copied {} video(s) to {}\n", n, (out_dir / media).string());
  } else {
    o.media_prefix = with_slash(fs::relative(fs::absolute(run), out_dir).generic_string());
  }
  LineageSvg lineage = lineage_svg(r);
  o.lineage_svg = lineage.svg;
  o.lineage_error = lineage.error;
  if (!lineage.error.empty()) fmt::print(stderr, "report: no lineage graph: {}\n", lineage.error);
  std::string page = report_page(r, o);
  write_file_atomic(out.string(), page);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print("wrote {} ({} individuals, {} generations, {:.0f} kB, {:.2f} s{})\n", out.string(),
             r.individuals.size(), r.generations.size(), static_cast<double>(page.size()) / 1024.0, seconds,
             r.overview.state == "running" ? "; the run is still going: this is a snapshot" : "");
  return 0;
}

}  // namespace

int run_report(const ReportArgs& args) {
  auto start = std::chrono::steady_clock::now();
  try {
    if (args.compare) return compare(args);
    if (args.runs.size() != 1) {
      fmt::print(stderr, "revolvec report: give one run, or several with --compare\n");
      return 2;
    }
    return single(args, start);
  } catch (const std::exception& e) {  // ReportError (not a run, unreadable) and I/O errors
    fmt::print(stderr, "revolvec report: {}\n", e.what());
    return 2;
  }
}

}  // namespace rv::cli
