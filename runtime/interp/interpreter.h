// The reference interpreter: evaluates a checked program by walking its
// expression trees, one environment step at a time.
//
// It exists to define what a program means independently of LLVM: the JIT
// is tested against it bit for bit on random programs and inputs, and
// `revolvec eval --engine interp` uses it. It is straightforward rather than
// fast (vectors are materialised, values are tagged).
//
// Outputs are laid out as out[0] = total, out[1 + k] = component k, for
// both engines.
#pragma once

#include <span>

#include "compiler/checked/checked.h"

namespace rv {

class Interpreter {
 public:
  explicit Interpreter(const checked::Program& program) : program_(program) {}

  std::size_t output_count() const { return 1 + program_.components.size(); }

  // `slots` holds the environment's variables (program.slot_count of them);
  // `out` receives output_count() values.
  void evaluate(std::span<const double> slots, std::span<double> out) const;

 private:
  const checked::Program& program_;
};

}  // namespace rv
