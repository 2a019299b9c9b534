#include "compiler/export/python_export.h"

#include <map>
#include <optional>

#include "compiler/export/python_expr.h"
#include "compiler/export/python_helpers.h"
#include "compiler/export/python_names.h"

namespace rv {

namespace {

using pyexport::ExprContext;
using pyexport::ExprWriter;

// The comments of each `let`, component and `total`, by name ("" for total).
void collect_comments(const syntax::Block& block, std::map<std::string, syntax::Comments>& out) {
  for (const syntax::Stmt& s : block.statements) {
    if (const auto* let = s.as<syntax::LetStmt>()) out.emplace(let->name, s.comments);
    if (const auto* c = s.as<syntax::ComponentStmt>()) out.emplace(c->name, s.comments);
    if (s.as<syntax::TotalStmt>()) out.emplace("", s.comments);
    if (s.as<syntax::SuccessStmt>()) out.emplace("success", s.comments);
    if (const auto* i = s.as<syntax::IfStmt>()) {
      for (const syntax::Block& b : i->blocks) collect_comments(b, out);
      if (i->else_block) collect_comments(*i->else_block, out);
    }
  }
}

std::string trim(const std::string& s) {
  std::size_t a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// Text safe inside a triple-quoted docstring.
std::string doc_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\\') out += "\\\\";
    else if (c == '"') out += "\\\"";
    else out += c;
  }
  return out;
}

std::string shape_of(const Type& t, bool batch) {
  if (!batch) {
    if (t.is_matrix()) return std::to_string(t.rows) + " lists of " + std::to_string(t.cols());
    if (t.is_vector()) return "a list of " + std::to_string(t.length);
    return "";
  }
  if (t.is_matrix()) return "shape (N, " + std::to_string(t.rows) + ", " + std::to_string(t.cols()) + ")";
  if (t.is_vector()) return "shape (N, " + std::to_string(t.length) + ")";
  return "shape (N,)";
}

std::string docstring(const syntax::Program& syntax, const checked::Program& p, PythonFlavour f,
                      const std::vector<std::string>& names) {
  std::string d = "    \"\"\"";
  for (std::size_t k = 0; k < syntax.leading_comments.size(); ++k) {
    std::string text = doc_text(trim(syntax.leading_comments[k]));
    d += (k == 0 || text.empty() ? "" : "    ") + text + "\n";
  }
  if (!syntax.leading_comments.empty()) d += "\n    ";
  d += "Reward `" + p.name + "` for the `" + p.env + "` environment, exported by revolvec (" + flavour_name(f) + ").\n\n";
  d += is_batch(f) ? "    Arguments are arrays over a batch of N environments:\n" : "    Arguments (one environment; vectors as lists, matrices as lists of rows):\n";
  for (std::size_t k = 0; k < p.inputs.size(); ++k) {
    const checked::Input& in = p.inputs[k];
    std::string shape = shape_of(in.type, is_batch(f));
    d += "        " + names[k] + ": " + to_string(in.type) + (shape.empty() ? "" : ", " + shape);
    if (names[k] != in.name) d += " (the schema's " + in.name + ")";
    for (const syntax::Param& param : syntax.params) {
      if (param.name == in.name && param.comments.trailing) d += " -- " + doc_text(trim(*param.comments.trailing));
    }
    d += "\n";
  }
  d += "\n    Returns (total, components): the reward and a dict of each component's value";
  d += is_batch(f) ? ",\n    all of shape (N,)" : "";
  d += checked::has_success_output(p) ? "; \"success\" is 1.0 or 0.0, not part of the total.\n" : ".\n";
  return d + "    \"\"\"\n";
}

std::string input_line(const checked::Input& in, const std::string& name, PythonFlavour f) {
  const Type& t = in.type;
  if (t.kind == ScalarKind::Int) return name + " = _int_input(" + name + ")";
  if (f == PythonFlavour::Python) {
    if (t.kind == ScalarKind::Bool) return name + " = bool(" + name + ")";
    if (t.is_matrix()) return name + " = [float(x) for row in " + name + " for x in row]";
    if (t.is_vector()) return name + " = [float(x) for x in " + name + "]";
    return name + " = float(" + name + ")";
  }
  std::string as = f == PythonFlavour::Numpy ? "np.asarray(" : "torch.as_tensor(";
  if (t.kind == ScalarKind::Bool) return name + " = " + as + name + ") != 0";
  std::string dtype = f == PythonFlavour::Numpy ? ", dtype=np.float64)" : ", dtype=torch.float64)";
  if (t.is_vector()) return name + " = " + as + name + dtype + ".reshape(-1, " + std::to_string(t.length) + ")";
  return name + " = " + as + name + dtype;
}

class FunctionWriter {
 public:
  FunctionWriter(const syntax::Program& s, const checked::Program& p, PythonFlavour f)
      : syntax_(s), program_(p), flavour_(f) {
    ctx_.flavour = f;
    ctx_.program = &p;
    function_name_ = names_.add(p.name);
    for (const checked::Input& in : p.inputs) ctx_.input_names.push_back(names_.add(in.name));
    for (const checked::Local& l : p.locals) ctx_.local_names.push_back(names_.add(l.name));
    collect_comments(s.body, comments_);
  }

  std::string write() {
    std::string head = "def " + function_name_ + "(" + signature() + "):\n" + docstring(syntax_, program_, flavour_, ctx_.input_names);
    std::string body = inputs() + statements();
    std::string file = "# Generated by `revolvec export --to " + std::string(flavour_name(flavour_)) + "` from reward " +
                       program_.name + " for " + program_.env + ".\n# The meaning of each helper: docs/export.md.\n";
    file += "import math\n";
    if (flavour_ == PythonFlavour::Numpy) file += "\nimport numpy as np\n";
    if (flavour_ == PythonFlavour::Torch) file += "\nimport torch\n";
    file += pyexport::helper_source(helpers_, flavour_);
    return file + "\n\n" + head + body;
  }

 private:
  const syntax::Program& syntax_;
  const checked::Program& program_;
  PythonFlavour flavour_;
  pyexport::NameTable names_;
  std::string function_name_;
  ExprContext ctx_;
  std::map<std::string, syntax::Comments> comments_;
  std::set<std::string> helpers_;

  std::string signature() const {
    std::string s;
    for (const std::string& n : ctx_.input_names) s += (s.empty() ? "" : ", ") + n;
    if (s.empty() && is_batch(flavour_)) s = "batch_size=1";
    return s;
  }

  std::string inputs() {
    std::string out;
    for (std::size_t k = 0; k < program_.inputs.size(); ++k) {
      out += "    " + input_line(program_.inputs[k], ctx_.input_names[k], flavour_) + "\n";
      if (program_.inputs[k].type.kind == ScalarKind::Int) helpers_.insert("_int_input");
    }
    if (is_batch(flavour_)) {
      out += "    _n = " + (ctx_.input_names.empty() ? std::string("batch_size") : ctx_.input_names[0] + ".shape[0]") + "\n";
    }
    return out;
  }

  std::string statement(ExprWriter& w, const std::string& name, const checked::Expr& value,
                        const syntax::Comments* comments, const std::string& indent) {
    std::vector<std::string> pending;
    std::string text = w.write_value(value, pending);
    std::string out;
    if (comments) {
      for (const std::string& c : comments->leading) out += indent + "#" + c + "\n";
    }
    for (const std::string& p : pending) out += indent + p + "\n";
    out += indent + name + " = " + text;
    if (comments && comments->trailing) out += "  #" + *comments->trailing;
    return out + "\n";
  }

  std::string statements() {
    bool np = flavour_ == PythonFlavour::Numpy;
    std::string indent = np ? "        " : "    ";
    std::string out = np ? "    with np.errstate(all=\"ignore\"):  # IEEE inf and NaN, int64 wrap-around\n" : "";
    ExprWriter w(ctx_);
    for (std::size_t k = 0; k < program_.locals.size(); ++k) {
      const checked::Local& l = program_.locals[k];
      ctx_.local_is_array.push_back(w.is_array(*l.value));
      bool named = l.kind == checked::LocalKind::Let || l.kind == checked::LocalKind::Component;
      auto c = comments_.find(l.name);
      std::optional<syntax::Comments> comments;
      if (named && c != comments_.end()) {  // the first definition of the name gets them
        comments = c->second;
        comments_.erase(c);
      }
      out += statement(w, ctx_.local_names[k], *l.value, comments ? &*comments : nullptr, indent);
    }
    auto c = comments_.find("");
    out += statement(w, "total", *program_.total, c != comments_.end() ? &c->second : nullptr, indent);
    helpers_.insert(w.helpers_used().begin(), w.helpers_used().end());
    return out + "    return " + returned() + "\n";
  }

  std::string returned() {
    bool batch = is_batch(flavour_);
    if (batch) helpers_.insert("_out");
    auto value = [&](const std::string& v) { return batch ? "_out(" + v + ", _n)" : "float(" + v + ")"; };
    std::string dict;
    for (const checked::Component& c : program_.components) {
      dict += (dict.empty() ? "" : ", ") + std::string("\"") + c.name + "\": " + value(ctx_.local_names[c.local]);
    }
    return value("total") + ", {" + dict + "}";
  }
};

}  // namespace

std::string export_python(const syntax::Program& syntax, const checked::Program& program, PythonFlavour flavour) {
  return FunctionWriter(syntax, program, flavour).write();
}

}  // namespace rv
