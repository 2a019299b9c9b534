#include "runtime/nonfinite.h"

#include <cmath>

#include "compiler/support/text.h"

namespace rv {

std::optional<NonFinitePolicy> parse_nonfinite_policy(std::string_view text) {
  if (text == "error") return NonFinitePolicy::Error;
  if (text == "bound") return NonFinitePolicy::Bound;
  if (text == "zero") return NonFinitePolicy::Zero;
  return std::nullopt;
}

const char* to_string(NonFinitePolicy policy) {
  switch (policy) {
    case NonFinitePolicy::Error: return "error";
    case NonFinitePolicy::Bound: return "bound";
    case NonFinitePolicy::Zero: return "zero";
  }
  return "?";
}

namespace {

[[noreturn]] void raise(std::size_t k, double value, std::span<const std::string> names) {
  std::string name = k < names.size() ? names[k] : "output " + std::to_string(k);
  throw NonFiniteReward(k, value, "reward output `" + name + "` is " + format_double(value));
}

}  // namespace

bool apply_nonfinite_policy(std::span<double> out, const NonFiniteOptions& options,
                            std::span<NonFiniteCounts> counts,
                            std::span<const std::string> names) {
  bool all_finite = true;
  for (std::size_t k = 0; k < out.size(); ++k) {
    double v = out[k];
    if (std::isfinite(v)) continue;
    all_finite = false;
    if (options.policy == NonFinitePolicy::Error) raise(k, v, names);
    if (std::isnan(v)) {
      ++counts[k].nan;
      out[k] = 0.0;
    } else if (v > 0) {
      ++counts[k].pos_inf;
      out[k] = options.policy == NonFinitePolicy::Bound ? options.bound : 0.0;
    } else {
      ++counts[k].neg_inf;
      out[k] = options.policy == NonFinitePolicy::Bound ? -options.bound : 0.0;
    }
  }
  return all_finite;
}

}  // namespace rv
