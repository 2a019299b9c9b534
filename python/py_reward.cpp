// The Reward class (py_reward.h).
#include "python/py_reward.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <mutex>

#include "python/py_errors.h"

namespace rv::py {

namespace pyb = pybind11;

namespace {

using Doubles2 = double __attribute__((vector_size(16)));
using Bits2 = uint64_t __attribute__((vector_size(16)));

// The bits of x - x for two values: all zero when both are finite.
inline Bits2 difference_bits(const double* values) {
  Doubles2 x;
  std::memcpy(&x, values, sizeof x);
  Doubles2 d = x - x;
  Bits2 b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

// Whether any of the n values is NaN or infinite. x - x is +0.0 (all bits
// zero) for every finite x and a NaN otherwise, so the bitwise or of the
// differences is zero exactly when all are finite. Written in SSE2-sized
// lanes of GCC's vector extension with four accumulators, which keeps the
// scan at a fraction of a nanosecond per value.
bool any_nonfinite(const double* values, int64_t n) {
  Bits2 a = {}, b = {}, c = {}, d = {};
  int64_t i = 0;
  for (; i + 8 <= n; i += 8) {
    a |= difference_bits(values + i);
    b |= difference_bits(values + i + 2);
    c |= difference_bits(values + i + 4);
    d |= difference_bits(values + i + 6);
  }
  Bits2 all = a | b | c | d;
  bool bad = (all[0] | all[1]) != 0;
  for (; i < n; ++i) bad = bad || !(values[i] - values[i] == 0.0);
  return bad;
}

}  // namespace

Reward::Reward(std::shared_ptr<ProgramData> program, CompiledReward compiled, NonFiniteOptions nonfinite)
    : program_(std::move(program)),
      layout_(*program_->schema, *program_->result.checked),
      nonfinite_(nonfinite) {
  names_ = compiled.output_names();
  for (std::size_t k = 1; k < names_.size(); ++k) keys_.emplace_back(names_[k]);
  counts_.resize(names_.size());
  out_.resize(names_.size());
  compiled_ = std::make_shared<const CompiledReward>(std::move(compiled));
}

const std::vector<std::string>& Reward::output_names() const { return names_; }

std::shared_ptr<const CompiledReward> Reward::get() const {
  if (!compiled_) raise_closed_error("the reward was closed; compile the program again");
  return compiled_;
}

pyb::dict Reward::components(const double* values, int64_t stride) const {
  pyb::dict out;
  for (std::size_t k = 0; k < keys_.size(); ++k) out[keys_[k]] = pyb::float_(values[(k + 1) * stride]);
  return out;
}

pyb::tuple Reward::call(pyb::handle variables) {
  std::shared_ptr<const CompiledReward> code = get();
  layout_.fill_step(variables, slots_);
  code->evaluate(slots_.data(), out_.data());
  if (any_nonfinite(out_.data(), static_cast<int64_t>(out_.size()))) {
    std::lock_guard<std::mutex> lock(counts_mutex_);
    try {
      apply_nonfinite_policy(out_, nonfinite_, counts_, names_);
    } catch (const NonFiniteReward& e) {
      raise_nonfinite_error(e.what());
    }
  }
  return pyb::make_tuple(out_[0], components(out_.data(), 1));
}


// The policy on each environment that has a non-finite output; the first
// error (policy "error") is reported in `error` instead of thrown.
void Reward::apply_policy(double* out, int64_t n, std::string& error) {
  std::size_t outputs = names_.size();
  if (!any_nonfinite(out, static_cast<int64_t>(outputs) * n)) return;
  std::lock_guard<std::mutex> lock(counts_mutex_);  // batches of other threads count too
  std::vector<double> column(outputs);
  for (int64_t i = 0; i < n; ++i) {
    bool finite = true;
    for (std::size_t k = 0; k < outputs; ++k) finite = finite && std::isfinite(out[k * n + i]);
    if (finite) continue;
    for (std::size_t k = 0; k < outputs; ++k) column[k] = out[k * n + i];
    try {
      apply_nonfinite_policy(column, nonfinite_, counts_, names_);
    } catch (const NonFiniteReward& e) {
      error = "environment " + std::to_string(i) + ": " + e.what();
      return;
    }
    for (std::size_t k = 0; k < outputs; ++k) out[k * n + i] = column[k];
  }
}

// The caller's `out` when it is a writable float64 C-order (outputs, N)
// array, a new one when none is given.
pyb::array_t<double> Reward::output_array(pyb::handle given, int64_t n) const {
  auto outputs = static_cast<pyb::ssize_t>(names_.size());
  if (given.is_none()) return pyb::array_t<double>({outputs, static_cast<pyb::ssize_t>(n)});
  bool fits = pyb::isinstance<pyb::array_t<double>>(given);
  pyb::array a = pyb::reinterpret_borrow<pyb::array>(given);
  fits = fits && a.ndim() == 2 && a.shape(0) == outputs && a.shape(1) == n && a.writeable() &&
         (a.flags() & pyb::array::c_style) != 0;
  if (!fits) {
    raise_input_error("out must be a writable float64 C-order array of shape (" + std::to_string(outputs) + ", " +
                      std::to_string(n) + "): the total, then each component");
  }
  return pyb::reinterpret_borrow<pyb::array_t<double>>(given);
}

pyb::tuple Reward::batch(pyb::handle variables, pyb::handle given_out) {
  std::shared_ptr<const CompiledReward> code = get();
  InputLayout::Batch in = layout_.fill_batch(variables);
  auto outputs = static_cast<pyb::ssize_t>(names_.size());
  pyb::array_t<double> out = output_array(given_out, in.n);
  double* data = out.mutable_data();
  std::string error;
  {
    pyb::gil_scoped_release release;
    released_gil_ = PyGILState_Check() == 0;
    if (in.n > 0) code->evaluate_batch(in.in, data, in.n, in.n);
    apply_policy(data, in.n, error);
  }
  if (!error.empty()) raise_nonfinite_error(error);
  // Each output a view of its row of `out`, which they keep alive.
  auto row = [&](pyb::ssize_t k) { return pyb::array_t<double>({in.n}, {sizeof(double)}, data + k * in.n, out); };
  pyb::dict parts;
  for (pyb::ssize_t k = 1; k < outputs; ++k) parts[keys_[static_cast<std::size_t>(k - 1)]] = row(k);
  return pyb::make_tuple(row(0), parts);
}

pyb::dict Reward::nonfinite_counts() const {
  std::lock_guard<std::mutex> lock(counts_mutex_);
  pyb::dict out;
  for (std::size_t k = 0; k < names_.size(); ++k) {
    pyb::dict c;
    c["nan"] = counts_[k].nan;
    c["pos_inf"] = counts_[k].pos_inf;
    c["neg_inf"] = counts_[k].neg_inf;
    out[pyb::str(names_[k])] = c;
  }
  return out;
}

std::shared_ptr<Reward> compile_program(std::shared_ptr<ProgramData> program, const std::string& opt,
                                        const std::string& nonfinite, double bound) {
  CompileOptions options;
  if (opt == "O0") options.opt = OptLevel::O0;
  else if (opt != "O2") throw pyb::value_error("opt must be 'O0' or 'O2', not '" + opt + "'");
  std::optional<NonFinitePolicy> policy = parse_nonfinite_policy(nonfinite);
  if (!policy) throw pyb::value_error("nonfinite must be 'error', 'bound' or 'zero', not '" + nonfinite + "'");
  if (!(bound > 0) || !std::isfinite(bound)) throw pyb::value_error("bound must be a positive finite number");
  CompiledReward compiled = compile_reward(*program->result.checked, options);
  return std::make_shared<Reward>(std::move(program), std::move(compiled), NonFiniteOptions{*policy, bound});
}

void bind_reward(pyb::module_& m) {
  pyb::class_<Reward, std::shared_ptr<Reward>>(m, "Reward", "A JIT-compiled reward program.")
      .def("__call__", &Reward::call, pyb::arg("variables"),
           "(total, {component: value}) for one environment's variables: a dict or a flat array of slots.")
      .def("batch", &Reward::batch, pyb::arg("variables"), pyb::kw_only(), pyb::arg("out") = pyb::none(),
           "(totals, {component: values}) as numpy arrays for N environments: a dict of (N, ...) arrays "
           "or one (N, slots) array (float64 in Fortran order is read without a copy). The results are "
           "rows of one (outputs, N) array, `out` when given (reused across calls, no allocation).")
      .def("close", &Reward::close, "Frees the compiled code; later calls raise ClosedError.")
      .def_property_readonly("closed", &Reward::closed)
      .def_property_readonly("program", &Reward::program)
      .def_property_readonly("output_names", &Reward::output_names)
      .def_property_readonly("nonfinite_counts", &Reward::nonfinite_counts)
      .def_property_readonly("_last_batch_released_gil", &Reward::last_batch_released_gil)
      .def("__enter__", [](std::shared_ptr<Reward> r) { return r; })
      .def("__exit__", [](Reward& r, pyb::args) { r.close(); })
      .def("__repr__", [](const Reward& r) {
        std::string name = r.program()->result.checked->name;
        return "<revolvec.Reward " + name + (r.closed() ? " (closed)>" : ">");
      });
}

}  // namespace rv::py
