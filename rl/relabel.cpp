#include "rl/relabel.h"

#include <algorithm>
#include <chrono>
#include <span>
#include <stdexcept>
#include <string>

namespace rv::rl {

namespace {

// Rows [at, at + n) of the log as struct of arrays: slot s of row i at
// block[s * stride + i], the layout of the batched entry.
void transpose_chunk(const TransitionLog& log, std::size_t at, std::size_t n, std::size_t stride,
                     std::vector<double>& block) {
  for (std::size_t i = 0; i < n; ++i) {
    std::span<const double> slots = log.slots(at + i);
    for (std::size_t s = 0; s < slots.size(); ++s) block[s * stride + i] = slots[s];
  }
}

}  // namespace

Relabelled relabel(const TransitionLog& log, const CompiledReward& reward, const NonFiniteOptions& policy,
                   std::size_t chunk) {
  if (reward.slot_count() != log.slot_count()) {
    throw std::invalid_argument("the program reads " + std::to_string(reward.slot_count()) +
                                " variable slots but the inherited transitions hold " +
                                std::to_string(log.slot_count()));
  }
  auto started = std::chrono::steady_clock::now();
  chunk = std::max<std::size_t>(chunk, 1);
  Relabelled out;
  out.totals.resize(log.size());
  std::vector<double> in(std::max<std::size_t>(log.slot_count(), 1) * chunk), outputs(reward.output_count() * chunk);
  std::vector<double> step(reward.output_count());
  std::vector<NonFiniteCounts> counts(reward.output_count());
  for (std::size_t at = 0; at < log.size(); at += chunk) {
    std::size_t n = std::min(chunk, log.size() - at);
    transpose_chunk(log, at, n, chunk, in);
    reward.evaluate_batch(in.data(), outputs.data(), static_cast<int64_t>(n), static_cast<int64_t>(chunk));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < step.size(); ++k) step[k] = outputs[k * chunk + i];
      try {  // every output, as the online evaluator does; the total is output 0
        apply_nonfinite_policy(step, policy, counts, reward.output_names());
      } catch (const NonFiniteReward& e) {
        throw NonFiniteReward(e.output(), e.value(),
                              std::string(e.what()) + " on inherited transition " + std::to_string(at + i + 1) +
                                  " of " + std::to_string(log.size()));
      }
      out.totals[at + i] = step[0];
    }
  }
  for (const NonFiniteCounts& c : counts) out.replaced += c.total();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return out;
}

}  // namespace rv::rl
