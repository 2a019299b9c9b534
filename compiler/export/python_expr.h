// Writes one checked expression as Python text of a flavour. The checked
// form is already explicit (conversions, broadcasts, written-out matrix and
// mask operations), so each node becomes one Python operation or helper
// call: operators where Python/numpy/torch compute what the language does,
// a helper (python_helpers.h) where they do not. Subtrees nested too deeply
// for Python's parser are spilled into temporaries `_t0 = ...`.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "compiler/checked/checked.h"
#include "compiler/export/python_flavour.h"

namespace rv::pyexport {

struct ExprContext {
  PythonFlavour flavour = PythonFlavour::Numpy;
  std::vector<std::string> local_names;  // Python names of the checked locals
  std::vector<bool> local_is_array;      // batch flavours: holds a per-environment array
  const checked::Program* program = nullptr;
  std::vector<std::string> input_names;  // Python names of program->inputs
};

class ExprWriter {
 public:
  explicit ExprWriter(const ExprContext& context) : ctx_(context) {}

  // The expression as Python text; spilled temporaries go to `pending`
  // (statements to write before the one using the text).
  std::string write(const checked::Expr& e, std::vector<std::string>& pending);
  // The same, as a value that is a numpy/torch object even when constant.
  std::string write_value(const checked::Expr& e, std::vector<std::string>& pending);

  // Whether `e` varies per environment (depends on an input).
  bool is_array(const checked::Expr& e) const;
  const std::set<std::string>& helpers_used() const { return helpers_; }

 private:
  const ExprContext& ctx_;
  std::set<std::string> helpers_;
  std::vector<std::string>* pending_ = nullptr;
  int temp_count_ = 0;

  std::string node(const checked::Expr& e);
  std::string arg(const checked::Expr& e, std::size_t k);  // argument k of e, spilled when deep
  std::string constant(const checked::Expr& e, bool lifted) const;
  std::string input(const checked::Expr& e) const;
  std::string arithmetic(const checked::Expr& e, const std::vector<std::string>& a);
  std::string select(const checked::Expr& e, const std::vector<std::string>& a);
  std::string call(const checked::Expr& e, const std::vector<std::string>& a);
  std::string elementwise(const checked::Expr& e, const std::vector<std::string>& a);
  std::string scalar_math(BuiltinId id, bool is_int, const std::vector<std::string>& a);
  std::string to_float(const std::string& a) const;
  std::string helper(const std::string& name, const std::vector<std::string>& a);
  std::string lib(const char* numpy, const char* torch, const std::string& python) const;
  std::string per_element(const checked::Expr& e, const std::vector<std::string>& a,
                          std::string (ExprWriter::*scalar)(const checked::Expr&, const std::vector<std::string>&));
  std::string scalar_arith(const checked::Expr& e, const std::vector<std::string>& a);
  std::string scalar_call(const checked::Expr& e, const std::vector<std::string>& a);
  bool batch() const { return is_batch(ctx_.flavour); }
};

// A float literal that Python reads back to the same double.
std::string python_float(double x);

}  // namespace rv::pyexport
