#include "compiler/checked/checked.h"

#include <fmt/format.h>

#include "compiler/support/text.h"

namespace rv::checked {

const char* op_name(Op op) {
  switch (op) {
    case Op::Const: return "const";
    case Op::Input: return "input";
    case Op::Local: return "local";
    case Op::Neg: return "neg";
    case Op::Not: return "not";
    case Op::Add: return "add";
    case Op::Sub: return "sub";
    case Op::Mul: return "mul";
    case Op::Div: return "div";
    case Op::FloorDiv: return "floordiv";
    case Op::Mod: return "mod";
    case Op::Pow: return "pow";
    case Op::And: return "and";
    case Op::Or: return "or";
    case Op::Lt: return "lt";
    case Op::Le: return "le";
    case Op::Gt: return "gt";
    case Op::Ge: return "ge";
    case Op::Eq: return "eq";
    case Op::Ne: return "ne";
    case Op::Select: return "select";
    case Op::Call: return "call";
    case Op::Index: return "index";
    case Op::Slice: return "slice";
    case Op::MakeVector: return "vector";
    case Op::Broadcast: return "broadcast";
    case Op::IntToFloat: return "int_to_float";
  }
  return "?";
}

namespace {

const char* builtin_name(BuiltinId id) {
  for (const Builtin& b : all_builtins()) {
    if (b.id == id) return b.name.data();
  }
  return "?";
}

void dump_expr(const Expr& e, std::string& out) {
  switch (e.op) {
    case Op::Const:
      if (e.type.kind == ScalarKind::Bool) out += e.bvalue ? "true" : "false";
      else if (e.type.kind == ScalarKind::Int) out += std::to_string(e.ivalue);
      else out += format_double(e.fvalue);
      return;
    case Op::Input: out += fmt::format("slot[{}]", e.slot); break;
    case Op::Local: out += fmt::format("%{}", e.local); return;
    default: out += op_name(e.op); break;
  }
  if (e.op == Op::Call) out += std::string(" ") + builtin_name(e.builtin);
  if (e.op == Op::Index || e.op == Op::Slice) out += fmt::format(" {}", e.start);
  if (e.op == Op::Input) {
    out += ":" + to_string(e.type);
    return;
  }
  out += "(";
  for (std::size_t i = 0; i < e.args.size(); ++i) {
    if (i > 0) out += ", ";
    dump_expr(*e.args[i], out);
  }
  out += "):" + to_string(e.type);
}

const char* kind_name(LocalKind k) {
  switch (k) {
    case LocalKind::Let: return "let";
    case LocalKind::Component: return "component";
    case LocalKind::Temporary: return "temp";
    case LocalKind::Branch: return "branch";
  }
  return "?";
}

}  // namespace

ExprPtr clone(const Expr& e) {
  auto c = std::make_unique<Expr>();
  c->op = e.op;
  c->type = e.type;
  c->span = e.span;
  c->fvalue = e.fvalue;
  c->ivalue = e.ivalue;
  c->bvalue = e.bvalue;
  c->slot = e.slot;
  c->local = e.local;
  c->start = e.start;
  c->builtin = e.builtin;
  for (const ExprPtr& a : e.args) c->args.push_back(clone(*a));
  return c;
}

Program clone(const Program& p) {
  Program c;
  c.name = p.name;
  c.env = p.env;
  c.slot_count = p.slot_count;
  c.inputs = p.inputs;
  for (const Local& l : p.locals) {
    c.locals.push_back(Local{l.name, l.kind, l.value ? clone(*l.value) : nullptr, l.span,
                             l.read_at_compile_time});
  }
  c.components = p.components;
  c.total = p.total ? clone(*p.total) : nullptr;
  c.total_is_sum = p.total_is_sum;
  c.total_span = p.total_span;
  return c;
}

std::string dump(const Expr& expr) {
  std::string out;
  dump_expr(expr, out);
  return out;
}

std::string dump(const Program& p) {
  std::string out = fmt::format("reward {} for {} ({} slots)\n", p.name, p.env, p.slot_count);
  for (const Input& in : p.inputs) {
    out += fmt::format("  input {}: {} at slot {}{}\n", in.name, to_string(in.type), in.slot,
                       in.used ? "" : " (unused)");
  }
  for (std::size_t i = 0; i < p.locals.size(); ++i) {
    const Local& l = p.locals[i];
    out += fmt::format("  %{} {} {} = {}\n", i, kind_name(l.kind), l.name, dump(*l.value));
  }
  for (const Component& c : p.components) out += fmt::format("  component {} = %{}\n", c.name, c.local);
  out += fmt::format("  total{} = {}\n", p.total_is_sum ? " (sum of components)" : "",
                     p.total ? dump(*p.total) : "<none>");
  return out;
}

bool has_success_output(const Program& program) {
  return !program.components.empty() && program.components.back().is_success;
}

std::size_t term_count(const Program& program) {
  return program.components.size() - (has_success_output(program) ? 1 : 0);
}

}  // namespace rv::checked
