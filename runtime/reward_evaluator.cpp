#include "runtime/reward_evaluator.h"

#include <stdexcept>

namespace rv {

RewardEvaluator::RewardEvaluator(const CompiledReward& reward, NonFiniteOptions policy,
                                 uint64_t checkpoint_every)
    : reward_(reward), policy_(policy), out_(reward.output_count()),
      counts_(reward.output_count()), stats_(reward.output_names(), checkpoint_every) {}

double RewardEvaluator::step(std::span<const double> slots) {
  if (slots.size() < reward_.slot_count()) {
    throw std::invalid_argument("RewardEvaluator::step: the slot array is too short");
  }
  reward_.evaluate(slots.data(), out_.data());
  apply_nonfinite_policy(out_, policy_, counts_, reward_.output_names());
  stats_.add_step(out_);
  return out_[0];
}

uint64_t RewardEvaluator::nonfinite_replacements() const {
  uint64_t n = 0;
  for (const NonFiniteCounts& c : counts_) n += c.total();
  return n;
}

}  // namespace rv
