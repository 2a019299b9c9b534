#include "evolution/report/lineage_graph.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <iterator>
#include <set>

#include "evolution/execute/subprocess.h"
#include "evolution/run/run_dir.h"

namespace rv::evo {

namespace {

namespace fs = std::filesystem;

std::string edge_colour(const std::string& op) {
  if (op.find("crossover") != std::string::npos) return "#d9822b";
  if (op.find("mutation") != std::string::npos) return "#2b6cb0";
  return "#777777";
}

// Yellow (worst) to green (best) over the run's fitness range.
std::string fill_colour(const std::optional<double>& f, double lo, double hi) {
  if (!f) return "#dddddd";
  double t = hi > lo ? (*f - lo) / (hi - lo) : 1.0;
  int k = 1 + static_cast<int>(std::clamp(t, 0.0, 1.0) * 7.999);
  return fmt::format("/ylgn9/{}", k);
}

std::set<int64_t> best_line(const RunReport& r) {
  std::map<int64_t, const Individual*> by_id;
  for (const ReportIndividual& i : r.individuals) by_id[i.ind.id] = &i.ind;
  std::set<int64_t> line;
  std::vector<int64_t> todo;
  if (r.overview.best) todo.push_back(*r.overview.best);
  while (!todo.empty()) {
    int64_t id = todo.back();
    todo.pop_back();
    if (!line.insert(id).second || !by_id.count(id)) continue;
    for (int64_t p : by_id[id]->parents) todo.push_back(p);
  }
  return line;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
  return out;
}

}  // namespace

std::string lineage_dot(const RunReport& r) {
  double lo = 0, hi = 0;
  bool any = false;
  for (const ReportIndividual& i : r.individuals) {
    if (!i.ind.fitness) continue;
    lo = any ? std::min(lo, *i.ind.fitness) : *i.ind.fitness;
    hi = any ? std::max(hi, *i.ind.fitness) : *i.ind.fitness;
    any = true;
  }
  std::set<int64_t> line = best_line(r);
  std::string dot = "digraph lineage {\n  rankdir=TB; nodesep=0.15; ranksep=0.45;\n"
                    "  node [shape=box, style=\"rounded,filled\", fontname=\"sans-serif\", fontsize=10];\n"
                    "  edge [arrowsize=0.6];\n";
  std::map<int, std::vector<int64_t>> ranks;
  for (const ReportIndividual& i : r.individuals) {
    const Individual& d = i.ind;
    ranks[d.generation].push_back(d.id);
    std::string fit = d.fitness ? fmt::format("{:.4g}", *d.fitness) : std::string(status_name(d.status));
    dot += fmt::format(
        "  n{} [label=\"#{}\\n{}\", fillcolor=\"{}\", penwidth={}, URL=\"#individual-{}\", target=\"_self\", "
        "tooltip=\"#{} {} gen {}\", id=\"lineage-{}\"{}];\n",
        d.id, d.id, escape(fit), fill_colour(d.fitness, lo, hi), line.count(d.id) ? 2.5 : 0.6, d.id, d.id,
        escape(d.op), d.generation, d.id, d.fitness ? "" : ", fontcolor=\"#555555\", style=\"rounded,filled,dashed\"");
    for (int64_t p : d.parents) {
      bool on_line = line.count(p) && line.count(d.id);
      dot += fmt::format("  n{} -> n{} [color=\"{}\"{}];\n", p, d.id, edge_colour(d.op), on_line ? ", penwidth=2.2" : "");
    }
  }
  // A column of generation labels, chained, holds one row per generation
  // even where no edge spans two neighbouring ones.
  for (const auto& [g, ids] : ranks) {
    dot += fmt::format("  g{} [label=\"generation {}\", shape=plaintext, style=\"\", fontcolor=\"#555555\"];\n", g, g);
    if (g != ranks.begin()->first) dot += fmt::format("  g{} -> g{} [style=invis];\n", std::prev(ranks.find(g))->first, g);
    dot += fmt::format("  {{ rank=same; g{};", g);
    for (int64_t id : ids) dot += fmt::format(" n{};", id);
    dot += " }\n";
  }
  return dot + "}\n";
}

LineageSvg lineage_svg(const RunReport& r) {
  if (r.individuals.empty()) return {"", "the run has no individuals yet"};
  // One file per call: the feedback server may lay out two reports at once.
  static std::atomic<int> calls{0};
  fs::path tmp = fs::temp_directory_path() / fmt::format("revolvec-lineage-{}-{}.dot", ::getpid(), calls++);
  write_file_atomic(tmp.string(), lineage_dot(r));
  CommandResult c = run_command({"dot", "-Tsvg", tmp.string()}, 60);
  std::error_code ec;
  fs::remove(tmp, ec);
  if (!c.started) return {"", "Graphviz's `dot` was not found (install Debian's graphviz)"};
  if (!c.ok()) return {"", "Graphviz's `dot` failed: " + c.describe()};
  std::size_t start = c.out.find("<svg");
  if (start == std::string::npos) return {"", "Graphviz's `dot` wrote no SVG"};
  return {c.out.substr(start), ""};
}

}  // namespace rv::evo
