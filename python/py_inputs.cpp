// Python values into variable slots (py_inputs.h).
#include "python/py_inputs.h"

#include <algorithm>

#include "python/py_errors.h"

namespace rv::py {

namespace pyb = pybind11;

namespace {

using Doubles = pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>;

std::string shape_text(const pyb::array& a) {
  std::string s = "(";
  for (pyb::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// Whether `a`'s shape, after `skip` leading batch axes, holds one value of
// the variable: () or (1,) for a scalar, (k,) for float[k], (r, c) or
// (r*c,) for a matrix.
bool shape_fits(const pyb::array& a, pyb::ssize_t skip, uint32_t width, uint32_t rows) {
  pyb::ssize_t dims = a.ndim() - skip;
  if (dims == 0) return width == 1;
  if (dims == 1) return a.shape(skip) == width;
  return dims == 2 && rows && a.shape(skip) == rows && a.shape(skip + 1) == width / rows;
}

// Marks the slots `e` reads: an element or a slice of an input reads only
// those slots, an input used whole reads all of its own.
void mark_reads(const checked::Expr& e, std::vector<bool>& read) {
  bool input_arg = !e.args.empty() && e.args[0]->op == checked::Op::Input;
  if (input_arg && (e.op == checked::Op::Index || e.op == checked::Op::Slice)) {
    uint32_t first = e.args[0]->slot + e.start;
    uint32_t count = e.op == checked::Op::Index ? 1 : e.type.width();
    std::fill(read.begin() + first, read.begin() + first + count, true);
    return;
  }
  if (e.op == checked::Op::Input) {
    std::fill(read.begin() + e.slot, read.begin() + e.slot + e.type.width(), true);
  }
  for (const checked::ExprPtr& arg : e.args) mark_reads(*arg, read);
}

std::vector<uint32_t> slots_read(const checked::Program& program) {
  std::vector<bool> read(program.slot_count, false);
  for (const checked::Local& local : program.locals) mark_reads(*local.value, read);
  mark_reads(*program.total, read);
  std::vector<uint32_t> slots;
  for (uint32_t s = 0; s < program.slot_count; ++s) {
    if (read[s]) slots.push_back(s);
  }
  return slots;
}

}  // namespace

pyb::array as_number_array(pyb::handle value, const std::string& what) {
  pyb::object obj = pyb::reinterpret_borrow<pyb::object>(value);
  try {
    if (!pyb::isinstance<pyb::array>(obj)) {
      if (pyb::hasattr(obj, "detach") && pyb::hasattr(obj, "numpy")) {  // a torch tensor
        obj = obj.attr("detach")();
        std::string device = pyb::str(obj.attr("device").attr("type"));
        if (device != "cpu") {
          throw pyb::type_error(what + ": a tensor on the " + device + " device; move it to the CPU first");
        }
        obj = obj.attr("numpy")();  // shares the tensor's memory
      } else if (pyb::hasattr(obj, "__dlpack__")) {
        obj = pyb::module_::import("numpy").attr("from_dlpack")(obj);
      } else {
        obj = pyb::module_::import("numpy").attr("asarray")(obj);
      }
    }
  } catch (pyb::error_already_set& e) {
    if (!e.matches(PyExc_ValueError)) throw;
    raise_input_error(what + ": not an array of numbers (" + std::string(pyb::str(e.value())) + ")");
  }
  pyb::array a = obj;
  char kind = a.dtype().kind();
  if (kind != 'b' && kind != 'i' && kind != 'u' && kind != 'f') {
    throw pyb::type_error(what + ": expected real numbers, got dtype " + std::string(pyb::str(a.dtype())));
  }
  return a;
}

InputLayout::InputLayout(const Schema& schema, const checked::Program& program)
    : slot_count_(program.slot_count) {
  for (const auto* list : {&schema.variables, &schema.slices}) {
    for (const SchemaVariable& v : *list) {
      variables_.push_back({v.name, to_string(v.type), v.slot, v.type.width(), v.type.rows});
    }
  }
  for (const checked::Input& input : program.inputs) {
    if (input.used) read_.push_back({input.name, {input.slot, input.slot + input.type.width()}});
  }
  slots_read_ = slots_read(program);
}

const InputLayout::Variable& InputLayout::find(const std::string& name) const {
  for (const Variable& v : variables_) {
    if (v.name == name) return v;
  }
  std::string known;
  for (const Variable& v : variables_) known += (known.empty() ? "" : ", ") + v.name;
  raise_input_error("unknown variable '" + name + "'; the schema has: " + known);
}

void InputLayout::check_required(const std::vector<bool>& given) const {
  std::string missing;
  for (const auto& [name, range] : read_) {
    bool all = std::all_of(given.begin() + range.first, given.begin() + range.second, [](bool b) { return b; });
    if (!all && missing.find("'" + name + "'") == std::string::npos) {
      missing += (missing.empty() ? "'" : ", '") + name + "'";
    }
  }
  if (missing.empty()) return;
  bool one = missing.find(',') == std::string::npos;
  raise_input_error(std::string(one ? "missing variable " : "missing variables ") + missing +
                    (one ? ": the program reads it" : ": the program reads them"));
}

void InputLayout::fill_step(pyb::handle variables, std::vector<double>& slots) const {
  slots.assign(slot_count_, 0.0);
  if (!pyb::isinstance<pyb::dict>(variables)) {
    pyb::array a = as_number_array(variables, "the variables");
    if (a.ndim() != 1 || a.shape(0) != slot_count_) {
      raise_input_error("expected a dict of variables or a flat array of the schema's " +
                             std::to_string(slot_count_) + " slots, got shape " + shape_text(a) +
                             (a.ndim() == 2 ? "; for many environments use reward.batch" : ""));
    }
    Doubles d(a);
    std::copy(d.data(), d.data() + slot_count_, slots.begin());
    return;
  }
  std::vector<bool> given(slot_count_, false);
  for (auto [key, value] : pyb::reinterpret_borrow<pyb::dict>(variables)) {
    if (!pyb::isinstance<pyb::str>(key)) throw pyb::type_error("variable names must be strings");
    const Variable& v = find(key.cast<std::string>());
    if (v.width == 1 && (PyFloat_Check(value.ptr()) || PyLong_Check(value.ptr()))) {
      double x = PyFloat_AsDouble(value.ptr());
      if (x == -1.0 && PyErr_Occurred()) throw pyb::error_already_set();
      slots[v.slot] = x;
    } else {
      pyb::array a = as_number_array(value, "variable '" + v.name + "'");
      if (!shape_fits(a, 0, v.width, v.rows)) {
        raise_input_error("variable '" + v.name + "' is " + v.type + ", got shape " +
                               shape_text(a));
      }
      Doubles d(a);
      std::copy(d.data(), d.data() + v.width, slots.begin() + v.slot);
    }
    std::fill(given.begin() + v.slot, given.begin() + v.slot + v.width, true);
  }
  check_required(given);
}

InputLayout::Batch InputLayout::fill_batch(pyb::handle variables) const {
  if (pyb::isinstance<pyb::dict>(variables)) return batch_from_dict(pyb::reinterpret_borrow<pyb::dict>(variables));
  pyb::array a = as_number_array(variables, "the variables");
  if (a.ndim() != 2 || a.shape(1) != slot_count_) {
    raise_input_error("expected a dict of variables or an (N, " + std::to_string(slot_count_) +
                           ") array of the schema's slots, got shape " + shape_text(a));
  }
  return batch_from_array(a);
}

// An (N, slots) array: read in place when it is float64 in Fortran order
// (slot after slot, the JIT's layout); otherwise only the slots the
// program's expressions read (box 15 reads 6 of its 376-value observation)
// are copied into that layout, the rest left 0.
InputLayout::Batch InputLayout::batch_from_array(pyb::array a) const {
  int64_t n = a.shape(0);
  bool fortran = (a.flags() & pyb::array::f_style) != 0;
  if (fortran && a.dtype().kind() == 'f' && a.itemsize() == sizeof(double)) {
    return {a, static_cast<const double*>(a.data()), n};
  }
  Doubles rows(a);  // C order, float64 (a copy only when a is neither)
  const double* src = rows.data();
  Doubles soa({static_cast<pyb::ssize_t>(slot_count_), static_cast<pyb::ssize_t>(n)});
  double* out = soa.mutable_data();
  std::fill(out, out + static_cast<int64_t>(slot_count_) * n, 0.0);
  // A transpose in tiles of environments, so the rows a tile reads stay in
  // cache while each of their slots is copied out.
  constexpr int64_t tile = 64;
  for (int64_t i0 = 0; i0 < n; i0 += tile) {
    int64_t i1 = std::min(n, i0 + tile);
    for (uint32_t s : slots_read_) {
      double* dst = out + static_cast<int64_t>(s) * n;
      for (int64_t i = i0; i < i1; ++i) dst[i] = src[i * slot_count_ + s];
    }
  }
  return {soa, soa.data(), n};
}

// Each array is either one value per environment (its first axis is the
// batch) or one value for all of them. The batch size comes from the arrays
// that can only be per-environment; an array that fits both ways (a float[1]
// given as (1,)) is per-environment only when its length is that size.
InputLayout::Batch InputLayout::batch_from_dict(pyb::dict variables) const {
  std::vector<Given> given_arrays;
  for (auto [key, value] : variables) {
    if (!pyb::isinstance<pyb::str>(key)) throw pyb::type_error("variable names must be strings");
    const Variable& v = find(key.cast<std::string>());
    pyb::array a = as_number_array(value, "variable '" + v.name + "'");
    Given g{&v, a, a.ndim() >= 1 && shape_fits(a, 1, v.width, v.rows), shape_fits(a, 0, v.width, v.rows)};
    if (!g.per_env && !g.single) {
      raise_input_error("variable '" + v.name + "' is " + v.type + ": expected shape (N" +
                        (v.width == 1 ? "" : ", ...") + "), got " + shape_text(a));
    }
    given_arrays.push_back(g);
  }
  int64_t n = -1;
  std::string first;
  for (bool only_per_env : {true, false}) {
    for (Given& g : given_arrays) {
      if (n >= 0 || !g.per_env || (only_per_env && g.single)) continue;
      n = g.a.shape(0), first = g.v->name;
    }
  }
  if (n < 0) n = 1;  // only single values: one environment
  for (Given& g : given_arrays) {
    g.per_env = g.per_env && g.a.shape(0) == n;
    if (!g.per_env && !g.single) {
      raise_input_error("variable '" + g.v->name + "' has " + std::to_string(g.a.shape(0)) + " environments, '" +
                        first + "' has " + std::to_string(n));
    }
  }
  return gather(given_arrays, n);
}

// The given arrays copied into the JIT's layout: slot s of environment i at
// s * n + i; slots no array names stay 0.
InputLayout::Batch InputLayout::gather(const std::vector<Given>& given_arrays, int64_t n) const {
  Doubles soa({static_cast<pyb::ssize_t>(slot_count_), static_cast<pyb::ssize_t>(n)});
  double* out = soa.mutable_data();
  std::fill(out, out + static_cast<int64_t>(slot_count_) * n, 0.0);
  std::vector<bool> given(slot_count_, false);
  for (const Given& g : given_arrays) {
    Doubles d(g.a);
    const double* src = d.data();
    uint32_t width = g.v->width;
    for (uint32_t j = 0; j < width; ++j) {
      double* dst = out + static_cast<int64_t>(g.v->slot + j) * n;
      for (int64_t i = 0; i < n; ++i) dst[i] = g.per_env ? src[i * width + j] : src[j];
    }
    std::fill(given.begin() + g.v->slot, given.begin() + g.v->slot + width, true);
  }
  check_required(given);
  return {soa, soa.data(), n};
}


}  // namespace rv::py
