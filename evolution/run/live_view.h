// The live view of `revolvec evolve`: on a terminal, a block of lines
// redrawn in place (generation and phase, individuals proposed / training /
// queued / done / failed, best and mean fitness per island, LLM use, what
// the loop waits for); otherwise one plain line per change, at most every
// `interval` seconds, so logs and CI output stay readable.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

#include "evolution/run/evolution_loop.h"

namespace rv::evo {

class LiveView {
 public:
  LiveView(std::FILE* out, bool terminal, double interval_seconds = 5);
  // `force` draws even when the last draw was a moment ago (the final state).
  void update(const Progress& p, bool force = false);
  void finish();  // leaves the last block on screen

 private:
  std::string render_block(const Progress& p) const;
  std::string render_line(const Progress& p) const;

  std::FILE* out_;
  bool terminal_;
  double interval_;
  int drawn_lines_ = 0;
  std::string last_line_, last_phase_;
  int last_generation_ = -1;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace rv::evo
