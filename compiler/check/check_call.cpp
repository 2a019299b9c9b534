// Calls of the checker: resolving a built-in by name and arity from the
// built-in table and typing its arguments by the table's shape rules.
#include <fmt/format.h>

#include "compiler/builtins/library_names.h"
#include "compiler/check/checker.h"
#include "compiler/support/text.h"

namespace rv::check_detail {

namespace {

std::string signatures(const std::vector<const Builtin*>& overloads) {
  std::vector<std::string> s;
  for (const Builtin* b : overloads) s.emplace_back(b->signature);
  return quoted_list(s);
}

// Help for common functions from Python and numpy that are not built-ins.
const char* python_hint(std::string_view name) {
  if (name == "square") return "write `x ** 2`";
  if (name == "select") return "use a conditional: `if c then a else b`, or `where(m, a, b)` for masks";
  if (name == "bool") return "use a comparison, such as `x > 0.0`";
  if (name == "linalg") return "for a Euclidean length write `norm(v)`";
  if (name == "average") return "write `mean(v)`";
  if (name == "array" || name == "asarray" || name == "list") {
    return "vectors are written `[a, b, c]`; inputs already have their declared types";
  }
  return nullptr;
}

}  // namespace

// A callee the built-ins do not have. The library table comes first, so a
// numpy or torch function is answered with its equivalent or with why there
// is none; a spelling is suggested only for what looks like a typo of a
// built-in, never for a longer or shorter name that means something else.
void Checker::unknown_function(const syntax::Call& c) {
  std::string name = c.callee;
  std::size_t dot = name.rfind('.');
  std::string last = dot == std::string::npos ? name : name.substr(dot + 1);
  const LibraryName* lib = find_library_name(name);
  if (dot != std::string::npos && !find_builtins(last).empty() && (!lib || lib->builtin == last)) {
    Diagnostic& d = diags_.error("RV1008", c.callee_span, "`" + name + "`: built-ins have no module prefix");
    if (name.rfind("torch.", 0) == 0 && (last == "std" || last == "var")) {  // the same name, another estimate
      d.note("`" + last + "` here divides by N, as numpy's does; torch's divides by N - 1 unless told otherwise")
          .help(last == "std" ? "for torch's value write `std(v) * sqrt(len(v) / (len(v) - 1))`, for numpy's `std(v)`"
                              : "for torch's value write `var(v) * len(v) / (len(v) - 1)`, for numpy's `var(v)`");
      return;
    }
    d.suggest(last, "write `" + last + "(...)`");
    return;
  }
  Diagnostic& d = diags_.error("RV1007", c.callee_span, "unknown function `" + name + "`");
  if (lib && !lib->builtin.empty()) {
    d.suggest(std::string(lib->builtin), "`" + last + "` is `" + std::string(lib->builtin) + "` here");
    return;
  }
  if (lib) {
    d.help(std::string(lib->how));
    return;
  }
  if (const char* hint = python_hint(last)) {
    d.help(hint);
    return;
  }
  std::vector<std::string> near = nearest_names(last, builtin_names(), 3, false);
  if (!near.empty() && dot == std::string::npos) {
    d.suggest(near[0], "did you mean " + quoted_list(near) + "?");
  } else {
    d.help("`revolvec builtins` lists the functions; there are no user-defined functions");
  }
}

ExprPtr Checker::call(const syntax::Call& c, SourceSpan span) {
  std::vector<const Builtin*> overloads = find_builtins(c.callee);
  std::vector<ExprPtr> args;
  bool ok = true;
  for (const syntax::ExprPtr& a : c.args) {
    args.push_back(expr(*a));
    ok &= args.back() != nullptr;
  }
  if (overloads.empty()) {
    unknown_function(c);
    return nullptr;
  }
  const Builtin* chosen = nullptr;
  for (const Builtin* b : overloads) {
    if (b->arity == c.args.size()) chosen = b;
  }
  if (!chosen) {
    std::string counts;
    diags_.error("RV2002", span,
                 fmt::format("`{}` does not take {} argument{}", c.callee, c.args.size(),
                             c.args.size() == 1 ? "" : "s"))
        .note("signatures: " + signatures(overloads));
    return nullptr;
  }
  if (!ok) return nullptr;
  if (!c.keywords.empty() && chosen->shape != BuiltinShape::Reduction) {
    diags_.error("RV0112", c.keywords[0].span, fmt::format("`{}` takes no `axis=`", c.callee))
        .help("`axis=` belongs to the reductions of a matrix: sum, mean, prod, std, var, norm, min and max");
    return nullptr;
  }
  return apply(*chosen, std::move(args), c, span);
}

ExprPtr Checker::apply(const Builtin& b, std::vector<ExprPtr> args, const syntax::Call& c,
                       SourceSpan span) {
  switch (b.shape) {
    case BuiltinShape::Elementwise: return elementwise(b, std::move(args), c, span);
    case BuiltinShape::Convert: return convert(b, std::move(args[0]), c, span);
    case BuiltinShape::Geometry: return geometry(b, std::move(args), c, span);
    case BuiltinShape::Mask: return mask_call(b, std::move(args), c, span);
    case BuiltinShape::Array: return array_call(b, std::move(args), c, span);
    default: return vector_call(b, std::move(args), c, span);
  }
}

ExprPtr Checker::elementwise(const Builtin& b, std::vector<ExprPtr> args, const syntax::Call& c,
                             SourceSpan span) {
  std::optional<Type> shape;
  bool all_int = true;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const Type& t = args[i]->type;
    if (!t.is_numeric()) {
      diags_.error("RV2003", c.args[i]->span,
                   fmt::format("`{}` takes numbers; argument {} is a {}", b.name, i + 1, to_string(t)))
          .help("convert with `float(...)`");
      return nullptr;
    }
    if (t.is_vector()) {
      std::optional<Type> s = shape ? broadcast_shape(*shape, t) : t;
      if (!s) {
        Diagnostic& d = diags_.error("RV2006", span, shape->is_matrix() || t.is_matrix()
                                                         ? fmt::format("arguments of `{}` have shapes that do not combine", b.name)
                                                         : fmt::format("arguments of `{}` are vectors of different lengths", b.name));
        if (shape->is_matrix() || t.is_matrix()) d.note(kShapeNote);
        return nullptr;
      }
      shape = s;
    }
    all_int &= t.kind == ScalarKind::Int;
  }
  Type result = shape ? *shape : (all_int && b.int_overload ? Type::int_() : Type::float_());
  for (ExprPtr& a : args) a = shape ? broadcast_to(std::move(a), result) : coerce(std::move(a), result);
  ExprPtr e = make_node(Op::Call, result, span, std::move(args));
  e->builtin = b.id;
  return e;
}

ExprPtr Checker::convert(const Builtin& b, ExprPtr arg, const syntax::Call& c, SourceSpan span) {
  if (arg->type.is_mask() && b.id == BuiltinId::ToFloat) {  // its elements are 1.0 and 0.0 already
    arg->type = arg->type.as_mask(false);
    return arg;
  }
  if (arg->type.is_vector()) {
    diags_.error("RV2003", c.args[0]->span,
                 fmt::format("`{}` takes a scalar; this is a {}", b.name, to_string(arg->type)));
    return nullptr;
  }
  bool to_float_target = b.id == BuiltinId::ToFloat;
  ScalarKind target = to_float_target ? ScalarKind::Float : ScalarKind::Int;
  if (arg->type.kind == target) return arg;
  if (to_float_target && arg->type.kind == ScalarKind::Int) return to_float(std::move(arg));
  std::vector<ExprPtr> args;
  args.push_back(std::move(arg));
  ExprPtr e = make_node(Op::Call, Type{target, 0}, span, std::move(args));
  e->builtin = b.id;
  return e;
}

ExprPtr Checker::vector_call(const Builtin& b, std::vector<ExprPtr> args, const syntax::Call& c,
                             SourceSpan span) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i]->type.is_mask()) {
      diags_.error("RV2003", c.args[i]->span,
                   fmt::format("`{}` takes numbers; this is a {}", b.name, to_string(args[i]->type)))
          .help("`count(m)` counts the true elements; `float(m)` gives them as 1.0 and 0.0");
      return nullptr;
    }
    if (b.shape == BuiltinShape::Dot && args[i]->type.is_matrix()) {
      diags_.error("RV2003", c.args[i]->span, "`dot` takes two float[N]; this is a " + to_string(args[i]->type))
          .help("`sum(a * b, axis=1)` gives the dot product of each row of `a` with `b`");
      return nullptr;
    }
    if (!args[i]->type.is_vector()) {
      diags_.error("RV2003", c.args[i]->span,
                   fmt::format("`{}` takes a float[N]; {} is a {}", b.name,
                               args.size() == 1 ? "the argument" : "argument " + std::to_string(i + 1),
                               to_string(args[i]->type)))
          .help(b.id == BuiltinId::MinOf || b.id == BuiltinId::MaxOf
                    ? "for two numbers write `" + std::string(b.name) + "(a, b)`"
                    : "vector functions reduce a vector; a scalar needs no reduction");
      return nullptr;
    }
  }
  if (!c.keywords.empty()) {
    std::optional<uint32_t> axis = axis_of(b, *args[0], c);
    if (!axis) return nullptr;
    return reduce_axis(b, std::move(args[0]), *axis, span);
  }
  if (b.shape == BuiltinShape::Len) {
    ExprPtr e = make_node(Op::Const, Type::int_(), span);
    e->ivalue = args[0]->type.is_matrix() ? args[0]->type.rows : args[0]->type.length;
    e->fvalue = static_cast<double>(e->ivalue);
    return e;
  }
  if (b.shape == BuiltinShape::Dot && args[0]->type.length != args[1]->type.length) {
    diags_.error("RV2006", span,
                 fmt::format("`dot` of vectors of different lengths: {} and {}",
                             to_string(args[0]->type), to_string(args[1]->type)));
    return nullptr;
  }
  ExprPtr e = make_node(Op::Call, Type::float_(), span, std::move(args));
  e->builtin = b.id;
  return e;
}

}  // namespace rv::check_detail
