// `revolvec eval reward.rv --input vars.json` and `revolvec compile --emit`.
//
// The input is one JSON object, or JSON lines (one object per line), mapping
// variable names (base variables or named slices) to numbers, bools, arrays
// of numbers, or the strings "nan", "inf", "-inf" (JSON has no literals for
// them). Variables the program reads must be present; the others are 0.
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.h"
#include "compiler/diagnostics/render.h"
#include "compiler/frontend.h"
#include "compiler/support/text.h"
#include "envs/registry.h"
#include "envs/schemas.h"
#include "runtime/interp/interpreter.h"
#include "runtime/jit/compiled_reward.h"
#include "runtime/nonfinite.h"

namespace rv::cli {

namespace {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double json_number(const nlohmann::json& v, const std::string& where) {
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (s == "nan") return std::nan("");
    if (s == "inf" || s == "+inf") return INFINITY;
    if (s == "-inf") return -INFINITY;
  }
  throw UsageError(where + ": expected a number, a bool, \"nan\", \"inf\" or \"-inf\", got " + v.dump());
}

// A matrix given as rows ([[x, y, z], ...]) as its elements row after row;
// anything else as it is.
nlohmann::json flatten_rows(const nlohmann::json& value, const Type& type) {
  if (!value.is_array() || value.size() != type.rows) return value;
  nlohmann::json flat = nlohmann::json::array();
  for (const nlohmann::json& row : value) {
    if (!row.is_array() || row.size() != type.cols()) return value;
    for (const nlohmann::json& x : row) flat.push_back(x);
  }
  return flat;
}

// Fills the slot array of `schema` from one JSON object.
std::vector<double> slots_from_json(const nlohmann::json& obj, const Schema& schema,
                                    const checked::Program& program, const std::string& where) {
  if (!obj.is_object()) throw UsageError(where + ": expected a JSON object of variables");
  std::vector<double> slots(schema.slot_count, 0.0);
  for (const auto& [name, value] : obj.items()) {
    const SchemaVariable* v = schema.find(name);
    if (!v) throw UsageError(where + ": `" + name + "` is not a variable of `" + schema.name + "`");
    std::string at = where + ", `" + name + "`";
    if (v->type.is_vector()) {
      nlohmann::json flat = v->type.is_matrix() ? flatten_rows(value, v->type) : value;
      if (!flat.is_array() || flat.size() != v->type.length) {
        throw UsageError(at + ": expected an array of " + std::to_string(v->type.length) + " numbers" +
                         (v->type.is_matrix() ? fmt::format(", or of {} rows of {}", v->type.rows, v->type.cols()) : ""));
      }
      for (uint32_t i = 0; i < v->type.length; ++i) slots[v->slot + i] = json_number(flat[i], at);
    } else {
      slots[v->slot] = json_number(value, at);
    }
  }
  for (const checked::Input& in : program.inputs) {
    bool given = obj.contains(in.name);
    if (const SchemaVariable* v = schema.find(in.name); v && v->slice_of) given |= obj.contains(*v->slice_of);
    if (!given) throw UsageError(where + ": the program reads `" + in.name + "`, which is missing");
  }
  return slots;
}

std::vector<nlohmann::json> read_inputs(const std::string& path) {
  std::ifstream file;
  std::istream* in = &std::cin;
  if (path != "-") {
    file.open(path);
    if (!file) throw UsageError("cannot read " + path);
    in = &file;
  }
  std::stringstream all;
  all << in->rdbuf();
  std::string text = all.str();
  std::vector<nlohmann::json> out;
  nlohmann::json whole = nlohmann::json::parse(text, nullptr, false);
  if (!whole.is_discarded()) {
    out.push_back(std::move(whole));
    return out;
  }
  std::istringstream lines(text);
  std::size_t number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) throw UsageError(path + ":" + std::to_string(number) + ": not valid JSON");
    out.push_back(std::move(j));
  }
  return out;
}

nlohmann::json json_value(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

void print_result(const std::vector<std::string>& names, const std::vector<double>& out,
                  bool json) {
  if (json) {
    nlohmann::json components = nlohmann::json::object();
    for (std::size_t k = 1; k < names.size(); ++k) components[names[k]] = json_value(out[k]);
    std::cout << nlohmann::json{{"total", json_value(out[0])}, {"components", components}}.dump() << "\n";
    return;
  }
  std::cout << "total = " << format_double(out[0]) << "\n";
  for (std::size_t k = 1; k < names.size(); ++k) {
    std::cout << "  " << names[k] << " = " << format_double(out[k]) << "\n";
  }
}

// Front end on the file; prints diagnostics. Returns the exit code on failure.
std::optional<int> check_for_eval(const std::string& file, const EvalArgs& args,
                                  std::optional<Schema>& override_schema, FrontendResult& r) {
  FrontendOptions options;
  options.lint = false;
  options.env_override = args.env;
  if (args.schema) {
    Diagnostics d;
    std::optional<SourceFile> f = load_source(*args.schema, d);
    if (f) override_schema = parse_schema(*f, d);
    if (!override_schema) {
      std::cerr << render_text(d.sorted(), f ? &*f : nullptr, *args.schema, {use_color(args.color, true)});
      return 2;
    }
    options.schema_override = &*override_schema;
  }
  const SchemaLibrary* schemas = task_schemas_or_report(args.task, options.env_override);
  if (!schemas) return 2;
  r = check_file(file, *schemas, options);
  if (r.ok()) return std::nullopt;
  std::cerr << render_text(r.diags.sorted(), r.source ? &*r.source : nullptr, file,
                           {use_color(args.color, true)});
  return r.io_error ? 2 : 1;
}

}  // namespace

int run_eval(const EvalArgs& args) {
  std::optional<Schema> override_schema;
  FrontendResult r;
  if (std::optional<int> code = check_for_eval(args.file, args, override_schema, r)) return *code;
  const checked::Program& program = *r.checked;
  std::optional<std::string> task_env;
  const Schema* schema = override_schema ? &*override_schema
                                         : task_schemas(args.task, task_env).find(task_env.value_or(args.env.value_or(program.env)));
  try {
    std::vector<nlohmann::json> inputs = read_inputs(args.input);
    std::optional<CompiledReward> jit;
    Interpreter interp(program);
    if (args.engine == "jit") jit.emplace(compile_reward(program, {args.opt == "O0" ? OptLevel::O0 : OptLevel::O2}));
    std::vector<std::string> names{"total"};
    for (const checked::Component& c : program.components) names.push_back(c.name);
    std::vector<NonFiniteCounts> counts(names.size());
    std::optional<NonFinitePolicy> policy = parse_nonfinite_policy(args.nonfinite);
    bool json = args.format == "json" || (args.format == "auto" && inputs.size() > 1);
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      std::string where = args.input + (inputs.size() > 1 ? ":" + std::to_string(i + 1) : "");
      std::vector<double> slots = slots_from_json(inputs[i], *schema, program, where);
      std::vector<double> out(names.size());
      if (jit) jit->evaluate(slots.data(), out.data());
      else interp.evaluate(slots, out);
      if (policy) apply_nonfinite_policy(out, {*policy, args.bound}, counts, names);
      print_result(names, out, json);
    }
  } catch (const UsageError& e) {
    std::cerr << "revolvec eval: " << e.what() << "\n";
    return 2;
  } catch (const NonFiniteReward& e) {
    std::cerr << "revolvec eval: " << e.what() << " (--nonfinite error)\n";
    return 1;
  }
  return 0;
}

int run_compile(const EvalArgs& args) {
  std::optional<Schema> override_schema;
  FrontendResult r;
  if (std::optional<int> code = check_for_eval(args.file, args, override_schema, r)) return *code;
  CompileOptions options{args.opt == "O0" ? OptLevel::O0 : OptLevel::O2};
  std::cout << (args.emit == "asm" ? emit_assembly(*r.checked, options)
                                   : emit_llvm_ir(*r.checked, options));
  return 0;
}

}  // namespace rv::cli
