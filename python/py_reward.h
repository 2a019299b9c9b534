// A compiled reward as the Python package calls it.
//
// Wraps the JIT's CompiledReward (runtime/jit/compiled_reward.h) with what a
// Python caller needs around it: the input layout (py_inputs.h), the
// non-finite policy of training (runtime/nonfinite.h) applied to every
// output, and a close() that frees the code at a moment the caller chooses.
// The reward keeps its program's data alive, so it stays valid when the
// Program object is deleted; after close() every call raises ClosedError.
// A batch runs without the GIL, so threads can evaluate batches side by side.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "python/py_inputs.h"
#include "python/py_program.h"
#include "runtime/jit/compiled_reward.h"
#include "runtime/nonfinite.h"

namespace rv::py {

class Reward {
 public:
  Reward(std::shared_ptr<ProgramData> program, CompiledReward compiled, NonFiniteOptions nonfinite);

  // (total, {component: value}) for one environment.
  pybind11::tuple call(pybind11::handle variables);
  // (totals[N], {component: values[N]}) for N environments: the rows of
  // one (outputs, N) array, `out` when given.
  pybind11::tuple batch(pybind11::handle variables, pybind11::handle out);
  void close() { compiled_.reset(); }
  bool closed() const { return compiled_ == nullptr; }

  const std::shared_ptr<ProgramData>& program() const { return program_; }
  const std::vector<std::string>& output_names() const;
  pybind11::dict nonfinite_counts() const;
  // Whether the last batch ran with the GIL released (for the tests).
  bool last_batch_released_gil() const { return released_gil_; }

 private:
  std::shared_ptr<const CompiledReward> get() const;  // raises ClosedError
  pybind11::dict components(const double* values, int64_t stride) const;
  pybind11::array_t<double> output_array(pybind11::handle given, int64_t n) const;
  void apply_policy(double* out, int64_t n, std::string& error);

  std::shared_ptr<ProgramData> program_;
  std::shared_ptr<const CompiledReward> compiled_;
  std::vector<std::string> names_;  // output names: "total", then the components
  std::vector<pybind11::str> keys_;  // the component names as Python strings
  InputLayout layout_;
  NonFiniteOptions nonfinite_;
  std::vector<NonFiniteCounts> counts_;  // guarded by counts_mutex_ (batches run without the GIL)
  mutable std::mutex counts_mutex_;
  std::vector<double> slots_, out_;  // a call's scratch (the GIL is held)
  bool released_gil_ = false;
};

std::shared_ptr<Reward> compile_program(std::shared_ptr<ProgramData> program, const std::string& opt,
                                        const std::string& nonfinite, double bound);

void bind_reward(pybind11::module_& m);

}  // namespace rv::py
