// The aspects of a task that judges tick ("lane keeping: satisfactory",
// "smooth steering: needs improvement"), each tied to a measurable property
// of an episode, so that a simulated judge's remarks carry information about
// the aspect instead of echoing who won.
//
// A task measures its aspects with a reward program of its own
// (envs/<task>/aspects.rv): one component per aspect, a score in [0, 1] at
// each step, where 0.5 is the line between satisfactory and needs
// improvement. An episode's score of an aspect is the mean of its steps
// (weighted by the component NAME_weight when the program has one, so that
// "corner handling" counts only the turning steps), or their minimum (a
// fall, a crash: what a viewer remembers) or maximum (reaching the handle
// once); the policy's score is the mean over its evaluation episodes.
// Scores are clipped to [0, 1]; a NaN step counts as 0.5.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace rv::envs {

enum class AspectOver { Mean, Min, Max };

struct AspectMeasure {
  std::string label;      // what the judges read ("lane keeping")
  std::string component;  // the component of the aspects program that scores it
  AspectOver over = AspectOver::Mean;
};

class AspectMeter {
 public:
  // `outputs`: the aspects program's output names (total first). Throws
  // std::invalid_argument for a measure whose component the program lacks.
  AspectMeter(std::vector<AspectMeasure> measures, const std::vector<std::string>& outputs);
  void step(std::span<const double> outputs);
  void end_episode();  // no-op for an episode without steps
  // Per aspect, in the measures' order: the mean over episodes of the
  // episode scores (0.5 when no episode was measured).
  std::vector<std::pair<std::string, double>> scores() const;

 private:
  struct Slot {
    std::size_t value = 0, weight = 0;  // output indices (weight 0: none)
    AspectOver over = AspectOver::Mean;
    double sum = 0, weights = 0, extreme = 0;
    bool any = false;
    double episodes_sum = 0;
  };
  std::vector<AspectMeasure> measures_;
  std::vector<Slot> slots_;
  int episodes_ = 0;
};

}  // namespace rv::envs
