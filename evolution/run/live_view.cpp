#include "evolution/run/live_view.h"

#include <fmt/format.h>

#include <algorithm>

namespace rv::evo {

LiveView::LiveView(std::FILE* out, bool terminal, double interval_seconds)
    : out_(out), terminal_(terminal), interval_(interval_seconds), last_(std::chrono::steady_clock::now()) {}

std::string LiveView::render_line(const Progress& p) const {
  std::string best = p.best ? fmt::format("{:.4g} (#{})", *p.best, p.best_id) : "-";
  std::string line = fmt::format(
      "generation {}/{} {}: proposed {} invalid {} training {} queued {} done {} failed {} | best {} | islands {}",
      p.generation, p.generations - 1, p.phase, p.proposed, p.invalid, p.training, p.queued, p.trained,
      p.failed, best, p.islands.size());
  if (p.llm_calls) {
    line += fmt::format(" | llm {} calls {} tokens{}", p.llm_calls, p.llm_tokens,
                        p.llm_estimated_tokens ? fmt::format(" ({} estimated)", p.llm_estimated_tokens) : "");
    if (p.priced) {
      line += fmt::format(" cost {:.4f} (generation {:.4f}, last call {:.4f})", p.llm_cost, p.generation_llm_cost,
                          p.last_call_cost);
    }
  }
  if (!p.waiting.empty()) line += " | " + p.waiting;
  return line;
}

std::string LiveView::render_block(const Progress& p) const {
  std::string s = render_line(p) + "\n";
  std::size_t shown = std::min<std::size_t>(p.islands.size(), 16);
  for (std::size_t k = 0; k < shown; ++k) {
    const Progress::Island& i = p.islands[k];
    s += fmt::format("  island {:>2}: {:>2} members  best {:>9.4g}  mean {:>9.4g}\n", i.island, i.members,
                     i.best, i.mean);
  }
  if (p.islands.size() > shown) s += fmt::format("  ... {} more islands\n", p.islands.size() - shown);
  return s;
}

void LiveView::update(const Progress& p, bool force) {
  auto now = std::chrono::steady_clock::now();
  double since = std::chrono::duration<double>(now - last_).count();
  if (terminal_) {
    if (!force && since < 0.2 && drawn_lines_ > 0) return;
    std::string block = render_block(p);
    if (drawn_lines_ > 0) std::fprintf(out_, "\x1b[%dA\x1b[J", drawn_lines_);
    std::fputs(block.c_str(), out_);
    drawn_lines_ = static_cast<int>(std::count(block.begin(), block.end(), '\n'));
  } else {
    std::string line = render_line(p);
    bool new_phase = p.phase != last_phase_ || p.generation != last_generation_;
    if (line == last_line_ || (!force && !new_phase && since < interval_)) return;
    std::fprintf(out_, "%s\n", line.c_str());
    last_line_ = line;
    last_phase_ = p.phase;
    last_generation_ = p.generation;
  }
  std::fflush(out_);
  last_ = now;
}

void LiveView::finish() {
  drawn_lines_ = 0;
  std::fflush(out_);
}

}  // namespace rv::evo
