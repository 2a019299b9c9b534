#include "compiler/lint/lint.h"

#include <functional>
#include <optional>
#include <set>

namespace rv {

namespace {

using checked::Expr;
using checked::Op;

void walk(const Expr& e, const std::function<void(const Expr&)>& visit) {
  visit(e);
  for (const checked::ExprPtr& a : e.args) walk(*a, visit);
}

// Strips wrappers that do not change what a literal means.
const Expr& unwrap(const Expr& e) {
  if ((e.op == Op::Neg || e.op == Op::IntToFloat || e.op == Op::Broadcast) && e.args.size() == 1) {
    return unwrap(*e.args[0]);
  }
  return e;
}

bool is_literal(const Expr& e) { return unwrap(e).op == Op::Const; }

class Linter {
 public:
  Linter(const checked::Program& p, Diagnostics& d) : p_(p), diags_(d) {
    refs_.assign(p.locals.size(), 0);
    for (const checked::Local& l : p.locals) count_refs(*l.value);
    if (p.total) count_refs(*p.total);
  }

  void run() {
    temperature_literals();
    unused_inputs();
    constant_components();
    ignored_components();
    unused_lets();
    no_components();
    success_never_true();
  }

 private:
  const checked::Program& p_;
  Diagnostics& diags_;
  std::vector<int> refs_;
  std::set<std::pair<uint32_t, uint32_t>> reported_;

  void count_refs(const Expr& e) {
    walk(e, [&](const Expr& x) {
      if (x.op == Op::Local) ++refs_[x.local];
    });
  }

  bool named_constant(uint32_t local) const {
    const checked::Local& l = p_.locals[local];
    return l.kind == checked::LocalKind::Let && is_literal(*l.value);
  }

  bool mentions_named_constant(const Expr& e) const {
    bool found = false;
    walk(e, [&](const Expr& x) { found |= x.op == Op::Local && named_constant(x.local); });
    return found;
  }

  // A literal factor of `arg` (x * 0.5, 0.5 * x, x / 0.1), other than +-1.
  static const Expr* literal_scale(const Expr& arg) {
    const Expr& a = unwrap(arg);
    if ((a.op != Op::Mul && a.op != Op::Div) || a.args.size() != 2) return nullptr;
    for (int side = a.op == Op::Div ? 1 : 0; side < 2; ++side) {
      const Expr& operand = *a.args[static_cast<std::size_t>(side)];
      const Expr& other = *a.args[static_cast<std::size_t>(1 - side)];
      const Expr& lit = unwrap(operand);
      bool unit = lit.op == Op::Const && (lit.type.kind == ScalarKind::Int
                                              ? (lit.ivalue == 1 || lit.ivalue == -1)
                                              : (lit.fvalue == 1.0 || lit.fvalue == -1.0));
      if (lit.op == Op::Const && !unit && !is_literal(other)) return &operand;
    }
    return nullptr;
  }

  void check_transforms(const Expr& root) {
    walk(root, [&](const Expr& e) {
      if (e.op != Op::Call) return;
      bool transform = false;
      const char* name = "";
      for (const Builtin& b : all_builtins()) {
        if (b.id == e.builtin) {
          transform = b.transform;
          name = b.name.data();
        }
      }
      if (!transform || e.args.empty() || mentions_named_constant(*e.args[0])) return;
      const Expr* lit = literal_scale(*e.args[0]);
      if (!lit || !reported_.insert({lit->span.line, lit->span.column}).second) return;
      diags_.warning("RV3001", lit->span,
                     std::string("`") + name + "` is scaled by a bare literal")
          .help("name the scale as a temperature, e.g. `let " + std::string(name) +
                "_temp = ...`, so it can be tuned on its own");
    });
  }

  void temperature_literals() {
    for (const checked::Local& l : p_.locals) check_transforms(*l.value);
    if (p_.total && !p_.total_is_sum) check_transforms(*p_.total);
  }

  void unused_inputs() {
    for (const checked::Input& in : p_.inputs) {
      if (!in.used) {
        diags_.warning("RV3002", in.span, "input `" + in.name + "` is never used")
            .help("remove it from the input list, or use it");
      }
    }
  }

  // Locals only read earlier locals, so one pass in order settles each.
  std::vector<bool> locals_reading_inputs() const {
    std::vector<bool> reads(p_.locals.size(), false);
    for (std::size_t i = 0; i < p_.locals.size(); ++i) {
      bool found = false;
      walk(*p_.locals[i].value, [&](const Expr& x) {
        found |= x.op == Op::Input || (x.op == Op::Local && reads[x.local]);
      });
      reads[i] = found;
    }
    return reads;
  }

  void constant_components() {
    std::vector<bool> reads = locals_reading_inputs();
    for (const checked::Component& c : p_.components) {
      if (!reads[c.local] && !c.is_success) {
        diags_.warning("RV3003", c.span, "component `" + c.name + "` is constant")
            .note("it reads no input, so it adds the same value at every step");
      }
    }
  }

  // Locals the total depends on, directly or through other locals (latest first).
  std::vector<bool> reachable_from_total() const {
    std::vector<bool> seen(p_.locals.size(), false);
    auto mark = [&](const Expr& e) {
      walk(e, [&](const Expr& x) {
        if (x.op == Op::Local) seen[x.local] = true;
      });
    };
    mark(*p_.total);
    for (std::size_t i = p_.locals.size(); i-- > 0;) {
      if (seen[i]) mark(*p_.locals[i].value);
    }
    return seen;
  }

  void ignored_components() {
    if (p_.total_is_sum || !p_.total) return;
    std::vector<bool> seen = reachable_from_total();
    for (const checked::Component& c : p_.components) {
      if (!seen[c.local] && !c.is_success) {
        diags_.warning("RV3004", c.span, "component `" + c.name + "` is not used by `total`")
            .help("use it in `total`, omit `total` to sum the components, or make it a `let`");
      }
    }
  }

  // A reward given by `total` alone: nothing for the statistics and the
  // feedback to break down.
  void no_components() {
    if (checked::term_count(p_) > 0 || !p_.total) return;
    diags_.warning("RV3006", p_.total->span, "the reward has no components: its statistics and feedback will be empty")
        .help("name its terms, `component NAME = ...`, and let the total sum them");
  }

  // The value of a bool or number known from constants alone, if it is.
  std::optional<double> constant(const Expr& e, int depth = 0) const {
    if (depth > 64) return std::nullopt;
    auto arg = [&](std::size_t i) { return constant(*e.args[i], depth + 1); };
    switch (e.op) {
      case Op::Const:
        return e.type.kind == ScalarKind::Bool ? (e.bvalue ? 1.0 : 0.0)
               : e.type.kind == ScalarKind::Int ? static_cast<double>(e.ivalue) : e.fvalue;
      case Op::Local: return p_.locals[e.local].value ? constant(*p_.locals[e.local].value, depth + 1) : std::nullopt;
      case Op::IntToFloat: return arg(0);
      case Op::Neg: if (auto a = arg(0)) return -*a; return std::nullopt;
      case Op::Not: if (auto a = arg(0)) return *a == 0.0 ? 1.0 : 0.0; return std::nullopt;
      case Op::Call: if (e.builtin == BuiltinId::ToFloat) return arg(0); return std::nullopt;
      case Op::Select: {
        auto c = arg(0);
        if (!c) return std::nullopt;
        return *c != 0.0 ? arg(1) : arg(2);
      }
      case Op::And: case Op::Or: {
        auto a = arg(0), b = arg(1);
        bool is_and = e.op == Op::And;
        if (a && b) return is_and ? double(*a != 0.0 && *b != 0.0) : double(*a != 0.0 || *b != 0.0);
        for (const auto& x : {a, b}) {  // false and ..., true or ...
          if (x && (*x != 0.0) != is_and) return is_and ? 0.0 : 1.0;
        }
        return std::nullopt;
      }
      case Op::Lt: case Op::Le: case Op::Gt: case Op::Ge: case Op::Eq: case Op::Ne: {
        auto a = arg(0), b = arg(1);
        if (!a || !b) return std::nullopt;
        switch (e.op) {
          case Op::Lt: return double(*a < *b);
          case Op::Le: return double(*a <= *b);
          case Op::Gt: return double(*a > *b);
          case Op::Ge: return double(*a >= *b);
          case Op::Eq: return double(*a == *b);
          default: return double(*a != *b);
        }
      }
      default: return std::nullopt;
    }
  }

  void success_never_true() {
    if (!checked::has_success_output(p_)) return;
    const checked::Component& c = p_.components.back();
    std::optional<double> v = constant(*p_.locals[c.local].value);
    if (v && *v == 0.0) {
      diags_.warning("RV3007", c.span, "`success` can never be true")
          .note("its value follows from constants alone and is false, so every episode counts as failed")
          .help("compare a task variable, such as `success = door_hinge_angle > 1.35`");
    }
  }

  void unused_lets() {
    for (std::size_t i = 0; i < p_.locals.size(); ++i) {
      const checked::Local& l = p_.locals[i];
      // A branch copy no select reads was a `let` on some branches of an
      // `if` only, and never used (a use would not have checked).
      bool let = l.kind == checked::LocalKind::Let || l.kind == checked::LocalKind::Branch;
      if (let && refs_[i] == 0 && !l.read_at_compile_time) {
        std::string name = l.name.substr(0, l.name.find('#'));
        diags_.warning("RV3005", l.span, "`" + name + "` is never used" +
                                             std::string(l.kind == checked::LocalKind::Branch ? " (inside an `if`)" : ""))
            .help("remove it, or use it");
      }
    }
  }
};

}  // namespace

void lint_program(const checked::Program& program, Diagnostics& diags) {
  Linter(program, diags).run();
}

}  // namespace rv
