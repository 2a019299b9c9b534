#include "envs/core/aspects.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rv::envs {

namespace {

std::size_t index_of(const std::vector<std::string>& names, const std::string& name) {
  auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? 0 : static_cast<std::size_t>(it - names.begin());
}

double score(double x) { return std::isnan(x) ? 0.5 : std::clamp(x, 0.0, 1.0); }

}  // namespace

AspectMeter::AspectMeter(std::vector<AspectMeasure> measures, const std::vector<std::string>& outputs)
    : measures_(std::move(measures)) {
  for (const AspectMeasure& m : measures_) {
    Slot s;
    s.value = index_of(outputs, m.component);
    if (s.value == 0) {
      throw std::invalid_argument(fmt::format("the aspects program has no component `{}` for the aspect \"{}\"",
                                              m.component, m.label));
    }
    s.weight = index_of(outputs, m.component + "_weight");
    s.over = m.over;
    slots_.push_back(s);
  }
}

void AspectMeter::step(std::span<const double> outputs) {
  for (Slot& s : slots_) {
    double x = score(outputs[s.value]);
    double w = s.weight ? std::max(0.0, std::isnan(outputs[s.weight]) ? 0.0 : outputs[s.weight]) : 1.0;
    s.sum += w * x;
    s.weights += w;
    if (!s.any) s.extreme = x;
    else s.extreme = s.over == AspectOver::Min ? std::min(s.extreme, x) : std::max(s.extreme, x);
    s.any = true;
  }
}

void AspectMeter::end_episode() {
  if (slots_.empty() || !slots_[0].any) return;
  for (Slot& s : slots_) {
    double episode = s.over != AspectOver::Mean ? s.extreme : s.weights > 0 ? s.sum / s.weights : 0.5;
    s.episodes_sum += episode;
    s.sum = s.weights = 0;
    s.any = false;
  }
  ++episodes_;
}

std::vector<std::pair<std::string, double>> AspectMeter::scores() const {
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    out.emplace_back(measures_[k].label, episodes_ ? slots_[k].episodes_sum / episodes_ : 0.5);
  }
  return out;
}

}  // namespace rv::envs
