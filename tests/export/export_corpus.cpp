// rv_export_corpus: the material of the `python_export` test. Writes one
// JSON file holding, for every program, its exported Python in the three
// flavours, random inputs (slot arrays, special values among them) and the
// JIT's outputs on them; tests/python/test_export.py runs the exported
// functions on the same inputs and compares. Doubles travel as their 64
// bits (JSON has no NaN or inf).
//
// The programs: the shipped .rv files (envs/ and examples/), random
// programs of the generator over every built-in schema, and one "probe"
// program per library function (exp, sin, pow, ...) with many inputs over
// its whole range, which measures each function's ulp distance on its own.
//
//   rv_export_corpus SOURCE_DIR OUT.json [RANDOM_PROGRAMS] [INPUTS_PER_PROGRAM]
#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "compiler/export/python_export.h"
#include "compiler/frontend.h"
#include "compiler/generate/random_program.h"
#include "compiler/support/random.h"
#include "compiler/syntax/printer.h"
#include "envs/schemas.h"
#include "runtime/jit/compiled_reward.h"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// A value for one slot: often an awkward one (zeros, subnormals, huge,
// inf, NaN, halves, values near int64's ends), else a plain or integral one.
double random_value(rv::Rng& rng) {
  static const double awkward[] = {0.0, -0.0, 5e-324, -5e-324, 1e-310, 2.2250738585072014e-308,
                                   1.7976931348623157e308, -1.7976931348623157e308, 1e308, -1e300,
                                   INFINITY, -INFINITY, NAN, 1.0, -1.0, 0.5, -0.5, 2.5, -2.5, 709.8,
                                   -745.2, 9.223372036854775807e18, -9.3e18, 3.0, 0.1, 1e-9};
  auto unit = [&rng]() { return rng.uniform(-1.0, 1.0); };
  switch (rng.below(10)) {
    case 0: case 1: case 2: return awkward[rng.below(std::size(awkward))];
    case 3: case 4: case 5: return unit() * 10.0;
    case 6: case 7: return std::round(unit() * 20.0);
    default: return unit() * std::pow(10.0, static_cast<double>(rng.below(600)) - 300.0);
  }
}

json bits(double x) { return std::bit_cast<uint64_t>(x); }

const char* kind_name(rv::ScalarKind k) {
  return k == rv::ScalarKind::Int ? "int" : k == rv::ScalarKind::Bool ? "bool" : "float";
}

// Names of the library functions a program calls (for attributing ulp).
void functions_used(const rv::checked::Expr& e, std::set<std::string>& out) {
  using rv::checked::Op;
  if (e.op == Op::Call) {
    for (const rv::Builtin& b : rv::all_builtins()) {
      if (b.id == e.builtin) out.insert(std::string(b.name));
    }
  }
  if (e.op == Op::Pow) out.insert("pow");
  for (const rv::checked::ExprPtr& a : e.args) functions_used(*a, out);
}

json program_entry(const std::string& origin, const rv::FrontendResult& r,
                   const std::vector<std::vector<double>>& inputs) {
  const rv::checked::Program& p = *r.checked;
  json entry = {{"origin", origin}, {"source", r.source->text()}};
  for (rv::PythonFlavour f : {rv::PythonFlavour::Numpy, rv::PythonFlavour::Torch, rv::PythonFlavour::Python}) {
    entry["code"][rv::flavour_name(f)] = rv::export_python(*r.syntax, p, f);
  }
  for (const rv::checked::Input& in : p.inputs) {
    entry["params"].push_back({{"name", in.name}, {"slot", in.slot}, {"width", in.type.width()},
                               {"kind", kind_name(in.type.kind)}, {"rows", in.type.rows},
                               {"vector", in.type.is_vector()}});
  }
  if (p.inputs.empty()) entry["params"] = json::array();
  std::set<std::string> used;
  for (const rv::checked::Local& l : p.locals) functions_used(*l.value, used);
  functions_used(*p.total, used);
  entry["functions"] = used;
  rv::CompiledReward jit = rv::compile_reward(p, {rv::OptLevel::O0});
  entry["output_names"] = jit.output_names();
  for (const std::vector<double>& slots : inputs) {
    std::vector<double> out(jit.output_count());
    jit.evaluate(slots.data(), out.data());
    json in = json::array(), o = json::array();
    for (double x : slots) in.push_back(bits(x));
    for (double x : out) o.push_back(bits(x));
    entry["inputs"].push_back(in);
    entry["outputs"].push_back(o);
  }
  return entry;
}

std::vector<std::vector<double>> random_inputs(uint32_t slots, int count, rv::Rng& rng) {
  std::vector<std::vector<double>> all(count, std::vector<double>(slots));
  for (auto& s : all) {
    for (double& x : s) x = random_value(rng);
  }
  return all;
}

// The .rv files under envs/ and examples/ that check (with the built-in
// schemas, or a task folder's own schema.toml beside them).
void shipped_programs(const fs::path& root, json& out, rv::Rng& rng, int inputs) {
  std::vector<fs::path> files;
  for (const char* dir : {"envs", "examples"}) {
    for (const auto& f : fs::recursive_directory_iterator(root / dir)) {
      if (f.path().extension() == ".rv" && f.path().string().find("invalid") == std::string::npos) files.push_back(f.path());
    }
  }
  std::sort(files.begin(), files.end());
  int skipped = 0;
  for (const fs::path& file : files) {
    rv::FrontendOptions options;
    options.lint = false;
    std::optional<rv::Schema> own;
    fs::path schema_file = file.parent_path() / "schema.toml";
    if (fs::exists(schema_file)) {
      rv::Diagnostics d;
      if (auto src = rv::load_source(schema_file.string(), d)) own = rv::parse_schema(*src, d);
    }
    rv::FrontendResult r = rv::check_file(file.string(), rv::envs::builtin_schemas(), options);
    if (!r.ok() && own) {
      options.schema_override = &*own;
      r = rv::check_file(file.string(), rv::envs::builtin_schemas(), options);
    }
    if (!r.ok()) {
      std::cerr << "export corpus: skipped " << file.string() << " (does not check on its own)\n";
      ++skipped;
      continue;
    }
    out.push_back(program_entry(fs::relative(file, root).string(), r, random_inputs(r.checked->slot_count, inputs * 4, rng)));
  }
  std::cerr << "export corpus: " << files.size() - skipped << " shipped programs, " << skipped << " skipped\n";
}

void random_programs(int count, json& out, rv::Rng& rng, int inputs) {
  const std::vector<rv::Schema>& schemas = rv::envs::builtin_schemas().all();
  for (int k = 0; k < count; ++k) {
    const rv::Schema& schema = schemas[k % schemas.size()];
    uint64_t seed = 5000 + k;
    std::string text = rv::syntax::print_program(rv::random_program(schema, seed));
    rv::SchemaLibrary lib;
    lib.add(schema);
    rv::FrontendOptions options;
    options.lint = false;
    rv::FrontendResult r = rv::check_text("generated.rv", text, lib, options);
    if (!r.ok()) throw std::runtime_error("generated program does not check: " + schema.name);
    out.push_back(program_entry("random " + schema.name + " seed " + std::to_string(seed), r,
                                random_inputs(r.checked->slot_count, inputs, rng)));
  }
}

// A schema of the shapes no built-in task declares (a matrix, an int, a
// bool, a Python keyword as a name) and programs written to reach what the
// generator rarely does: no inputs, names Python reserves, comments with
// quotes, a chain deep enough to be split into temporaries, int64 edges.
const char* const kExtraSchema = R"([environment]
name = "export_extras"
title = "export corner cases"
description = "Shapes and names the built-in schemas do not have."

[[variable]]
name = "points"
type = "float[3, 2]"
description = "three points in the plane, one per row"

[[variable]]
name = "count"
type = "int"
description = "a counter"

[[variable]]
name = "flag"
type = "bool"
description = "a switch"

[[variable]]
name = "lambda"
type = "float"
description = "a name that is a Python keyword"
)";

std::vector<std::string> extra_programs() {
  std::vector<std::string> texts = {
      "# Distances of the points to (1, lambda), a \"quoted\" word and a \\ backslash.\n"
      "reward matrix_rows for export_extras(points: float[3, 2], lambda: float) {\n"
      "    let target = [1.0, lambda]  # where the points should be\n"
      "    component near = -sum(norm(points - target, axis=1))\n"
      "    component column = max(points[:, 1]) + points[2, 0] + sum(sum(points, axis=0))\n"
      "    component flat = prod(flatten(points[0:2])) + mean(reshape(flatten(points), 2, 3)[1])\n"
      "}\n",
      "reward no_inputs for export_extras() {\n"
      "    let zero = 0.0\n"
      "    component inf = 1.0 / zero\n"
      "    component nan = zero / zero\n"
      "    component int_div = float(7 // 0 + 7 % 0)\n"
      "}\n",
      "reward names for export_extras(count: int, flag: bool, lambda: float) {\n"
      "    let np = lambda * 2.0\n"
      "    let float_value = np + 1.0\n"
      "    let None = if flag then float_value else -np\n"
      "    if flag and count > 3 {\n"
      "        let total_part = None % 3.0\n"
      "    } else {\n"
      "        let total_part = None // -0.0\n"
      "    }\n"
      "    let class = total_part\n"
      "    let _hidden = class + 1.0\n"
      "    let None_ = _hidden\n"
      "    component yield = None_ + class\n"
      "    success = not flag or count == 0\n"
      "}\n",
      "reward int_edges for export_extras(count: int, lambda: float) {\n"
      "    let big = count * 9223372036854775807 + 9223372036854775807\n"
      "    component wrapped = float(big - count * count) + float(-count) + float(abs(count))\n"
      "    component divided = float(count // 0 + count % -3 + count // -2 + int(lambda) // 7)\n"
      "    component limits = float(min(count, 5) + max(count, -5) + clip(count, -2, 2) + sign(count))\n"
      "}\n",
  };
  std::string chain = "reward deep_chain for export_extras(lambda: float) {\n    component c = lambda";
  for (int k = 0; k < 120; ++k) chain += k % 3 == 0 ? " + lambda * 0.5" : k % 3 == 1 ? " - 1.25" : " * lambda";
  texts.push_back(chain + "\n}\n");
  return texts;
}

void extra_cases(json& out, rv::Rng& rng, int inputs) {
  rv::Diagnostics diags;
  std::optional<rv::Schema> schema = rv::parse_schema(rv::SourceFile("extras.toml", kExtraSchema), diags);
  if (!schema) throw std::runtime_error("the extras schema does not parse");
  rv::SchemaLibrary lib;
  lib.add(*schema);
  for (const std::string& text : extra_programs()) {
    rv::FrontendOptions options;
    options.lint = false;
    rv::FrontendResult r = rv::check_text("extra.rv", text, lib, options);
    if (!r.ok()) throw std::runtime_error("an extra program does not check:\n" + text);
    out.push_back(program_entry("extra " + r.checked->name, r, random_inputs(r.checked->slot_count, inputs * 8, rng)));
  }
}

// One program per library function over `speed` (and `min_pos`), with
// inputs spread over many decades of both signs, and the awkward values.
void probe_programs(json& out, rv::Rng& rng) {
  const char* calls[] = {"exp(x)", "expm1(x)", "log(x)", "log1p(x)", "log2(x)", "log10(x)", "sqrt(x)",
                         "tanh(x)", "sigmoid(x)", "softplus(x)", "sin(x)", "cos(x)", "tan(x)", "asin(x)",
                         "acos(x)", "atan(x)", "sinh(x)", "cosh(x)", "floor(x)", "ceil(x)", "round(x)",
                         "pow(x, y)", "x ** y", "atan2(x, y)", "hypot(x, y)", "x % y", "x // y", "x / y"};
  const rv::Schema* driving = rv::envs::builtin_schemas().find("driving");
  auto u = [&rng]() { return rng.uniform(-1.0, 1.0); };
  for (const char* call : calls) {
    std::string text = std::string("reward probe for driving(speed: float, min_pos: float) {\n") +
                       "    let x = speed\n    let y = min_pos\n    component c = " + call + "\n}\n";
    rv::FrontendOptions options;
    options.lint = false;
    rv::FrontendResult r = rv::check_text("probe.rv", text, rv::envs::builtin_schemas(), options);
    if (!r.ok()) throw std::runtime_error(std::string("probe does not check: ") + call);
    std::vector<std::vector<double>> inputs;
    for (int k = 0; k < 3000; ++k) {
      std::vector<double> slots(driving->slot_count, 0.0);
      double scale = std::pow(10.0, u() * (k % 3 == 0 ? 300.0 : 3.0));
      slots[r.checked->inputs[0].slot] = k % 7 == 0 ? random_value(rng) : u() * scale;
      slots[r.checked->inputs[1].slot] = k % 5 == 0 ? random_value(rng) : u() * 10.0;
      inputs.push_back(slots);
    }
    json entry = program_entry(std::string("probe ") + call, r, inputs);
    entry["probe"] = call;
    out.push_back(entry);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: rv_export_corpus SOURCE_DIR OUT.json [RANDOM_PROGRAMS] [INPUTS_PER_PROGRAM]\n";
    return 2;
  }
  int count = argc > 3 ? std::atoi(argv[3]) : 1000;
  int inputs = argc > 4 ? std::atoi(argv[4]) : 8;
  rv::Rng rng(20261217);
  json programs = json::array();
  try {
    shipped_programs(argv[1], programs, rng, inputs);
    random_programs(count, programs, rng, inputs);
    extra_cases(programs, rng, inputs);
    rv::Rng probe_rng(7);  // the probes' inputs do not depend on the other programs
    probe_programs(programs, probe_rng);
  } catch (const std::exception& e) {
    std::cerr << "export corpus: " << e.what() << "\n";
    return 1;
  }
  std::ofstream(argv[2]) << json{{"programs", programs}}.dump();
  std::cerr << "export corpus: " << programs.size() << " programs written to " << argv[2] << "\n";
  return 0;
}
