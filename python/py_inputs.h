// Python values into a reward's variable slots.
//
// A compiled reward reads a flat array of f64 slots in the schema's order
// (compiler/schema/schema.h). Python users hold their variables as dicts of
// floats and sequences, numpy arrays or torch tensors; this module turns
// those into slots, one environment at a time (a (slots,) vector) or a whole
// batch at once (the JIT's struct-of-arrays layout: slot s of environment i
// at s * n + i). Every mismatch raises before the reward runs: an unknown
// or a missing variable and a wrong shape (InputError), a value that is not
// a number (TypeError). A batch in the JIT's own layout, a float64 (N, slots)
// array in Fortran order, is read where it lies, without a copy.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

#include "compiler/checked/checked.h"
#include "compiler/schema/schema.h"

namespace rv::py {

class InputLayout {
 public:
  InputLayout(const Schema& schema, const checked::Program& program);

  uint32_t slot_count() const { return slot_count_; }

  // One environment's slots from a dict of names or a (slots,) array.
  void fill_step(pybind11::handle variables, std::vector<double>& slots) const;

  // A batch's slots from a dict of (N, ...) arrays or one (N, slots) array:
  // `in` points at slot_count() rows of `n` values. `keep` holds whatever
  // array backs `in` (the caller's, when no copy was needed).
  struct Batch {
    pybind11::object keep;
    const double* in = nullptr;
    int64_t n = 0;
  };
  Batch fill_batch(pybind11::handle variables) const;

 private:
  struct Variable {
    std::string name, type;  // type as the schema writes it ("float[3]")
    uint32_t slot = 0, width = 1, rows = 0;
  };
  // A dict entry of a batch: one value per environment, or one for all.
  struct Given {
    const Variable* v;
    pybind11::array a;
    bool per_env, single;
  };
  const Variable& find(const std::string& name) const;
  void check_required(const std::vector<bool>& given) const;
  Batch batch_from_dict(pybind11::dict variables) const;
  Batch batch_from_array(pybind11::array array) const;
  Batch gather(const std::vector<Given>& given, int64_t n) const;

  std::vector<Variable> variables_;  // every name of the schema, base variables and slices
  std::vector<std::pair<std::string, std::pair<uint32_t, uint32_t>>> read_;  // input, [slot, end)
  std::vector<uint32_t> slots_read_;  // every slot an expression reads, ascending
  uint32_t slot_count_ = 0;
};

// A numpy view of a numpy array, a torch CPU tensor (shared memory) or
// anything with __dlpack__; other values through numpy.asarray. Raises
// TypeError for values that are not real numbers (strings, complex, objects).
pybind11::array as_number_array(pybind11::handle value, const std::string& what);

}  // namespace rv::py
