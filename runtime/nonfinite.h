// What happens to a reward that is NaN or infinite.
//
// LLM-written rewards overflow (exp of a large argument) and divide by zero;
// the language keeps those as IEEE values rather than trapping, and this
// host-side policy decides, per output (total and each component), what the
// optimiser gets instead. Every replacement is counted, so a run reports how
// often its reward misbehaved instead of training on NaN silently.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rv {

enum class NonFinitePolicy {
  Error,  // stop: throw NonFiniteReward
  Bound,  // +inf -> +bound, -inf -> -bound, NaN -> 0
  Zero,   // NaN and +-inf -> 0
};

struct NonFiniteOptions {
  NonFinitePolicy policy = NonFinitePolicy::Bound;
  double bound = 1e6;
};

std::optional<NonFinitePolicy> parse_nonfinite_policy(std::string_view text);
const char* to_string(NonFinitePolicy policy);

struct NonFiniteCounts {
  uint64_t nan = 0, pos_inf = 0, neg_inf = 0;
  uint64_t total() const { return nan + pos_inf + neg_inf; }
};

class NonFiniteReward : public std::runtime_error {
 public:
  NonFiniteReward(std::size_t output, double value, const std::string& what)
      : std::runtime_error(what), output_(output), value_(value) {}
  std::size_t output() const { return output_; }
  double value() const { return value_; }

 private:
  std::size_t output_;
  double value_;
};

// Applies the policy to `out` in place and adds to `counts` (one entry per
// output). Returns true when every value was finite. `names` (optional)
// labels outputs in the error message.
bool apply_nonfinite_policy(std::span<double> out, const NonFiniteOptions& options,
                            std::span<NonFiniteCounts> counts,
                            std::span<const std::string> names = {});

}  // namespace rv
