#include "envs/task/fitness_meter.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace rv::envs {

FitnessMeter::FitnessMeter(const TaskSpec& spec, const TaskPrograms& programs)
    : fitness_(spec.fitness), value_(programs.fitness), condition_(programs.success) {
  if (!value_) throw std::logic_error("the task's fitness program is not compiled");
  slots_.resize(value_->slot_count());
  out_.resize(std::max(value_->output_count(), condition_ ? condition_->output_count() : std::size_t{1}));
  begin_episode();
}

void FitnessMeter::begin_episode() {
  aggregate_ = 0;
  steps_ = 0;
  success_ = false;
}

void FitnessMeter::observe(const Env& env, StepResult r) {
  std::span<const double> v = env.variables();
  std::size_t n = v.size();
  if (slots_.size() != n + 4) throw std::logic_error("the fitness program does not fit the task's variables");
  std::copy(v.begin(), v.end(), slots_.begin());
  slots_[n] = env.episode_step();
  slots_[n + 1] = env.episode_step() * env.step_seconds();
  slots_[n + 2] = r.terminated ? 1.0 : 0.0;
  slots_[n + 3] = r.truncated ? 1.0 : 0.0;
  value_->evaluate(slots_.data(), out_.data());
  double x = out_[0];
  switch (fitness_.over) {
    case AggregateOver::Mean:
    case AggregateOver::Sum: aggregate_ += x; break;
    case AggregateOver::Final: aggregate_ = x; break;
    case AggregateOver::Min: aggregate_ = steps_ ? std::min(aggregate_, x) : x; break;
    case AggregateOver::Max: aggregate_ = steps_ ? std::max(aggregate_, x) : x; break;
  }
  ++steps_;
  if (condition_) {
    condition_->evaluate(slots_.data(), out_.data());
    success_ = out_[0] != 0.0;
  } else if (value_->has_success_output()) {  // the fitness program's own `success = c`
    success_ = out_[value_->output_count() - 1] != 0.0;
  }
}

double FitnessMeter::episode_fitness() const {
  if (fitness_.only_on_success && !success_) return fitness_.otherwise;
  if (steps_ == 0) return fitness_.over == AggregateOver::Sum ? 0.0 : fitness_.otherwise;
  double f = fitness_.over == AggregateOver::Mean ? aggregate_ / steps_ : aggregate_;
  return f / fitness_.divide_by;
}

double mean_fitness(std::span<const double> scores) {
  if (scores.empty()) return 0.0;
  return std::accumulate(scores.begin(), scores.end(), 0.0) / static_cast<double>(scores.size());
}

}  // namespace rv::envs
