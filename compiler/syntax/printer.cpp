#include "compiler/syntax/printer.h"

namespace rv::syntax {

namespace {

// Binding strength, lowest first; mirrors the rule order of grammar/Reward.g4.
enum Prec : int {
  kConditional = 0,
  kOr = 1,
  kAnd = 2,
  kNot = 3,
  kCompare = 4,
  kAdditive = 5,
  kMultiplicative = 6,
  kUnary = 7,
  kPower = 8,
  kPostfix = 9,
};

int binary_prec(BinaryOp op) {
  switch (op) {
    case BinaryOp::Or: return kOr;
    case BinaryOp::And: return kAnd;
    case BinaryOp::Add:
    case BinaryOp::Sub: return kAdditive;
    case BinaryOp::Mul:
    case BinaryOp::Div:
    case BinaryOp::FloorDiv:
    case BinaryOp::Mod: return kMultiplicative;
    case BinaryOp::Pow: return kPower;
  }
  return kPostfix;
}

int prec(const Expr& e) {
  if (e.as<Conditional>()) return kConditional;
  if (const auto* b = e.as<Binary>()) return binary_prec(b->op);
  if (const auto* u = e.as<Unary>()) return u->op == UnaryOp::Not ? kNot : kUnary;
  if (e.as<Compare>()) return kCompare;
  return kPostfix;
}

class ExprPrinter {
 public:
  std::string out;

  void print(const Expr& e, int min_prec) {
    bool parens = prec(e) < min_prec;
    if (parens) out += '(';
    std::visit([&](const auto& n) { node(n); }, e.node);
    if (parens) out += ')';
  }

 private:
  void list(const std::vector<ExprPtr>& items) {
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (i > 0) out += ", ";
      print(*items[i], kConditional);
    }
  }

  void node(const NumberLit& n) { out += n.text; }
  void node(const BoolLit& b) { out += b.value ? "true" : "false"; }
  void node(const Name& n) { out += n.name; }
  void node(const ErrorExpr&) { out += "<error>"; }

  void node(const Unary& u) {
    out += spelling(u.op);
    if (u.op == UnaryOp::Not) {
      out += ' ';
      print(*u.operand, kNot);
      return;
    }
    // `-(-x)` rather than `--x`; `-x ** 2` needs no parentheses.
    const auto* inner = u.operand->as<Unary>();
    print(*u.operand, inner && inner->op != UnaryOp::Not ? kPostfix : kUnary);
  }

  void node(const Binary& b) {
    int p = binary_prec(b.op);
    if (b.op == BinaryOp::Pow) {  // right-associative: postfix ** unary
      print(*b.lhs, kPostfix);
      out += " ** ";
      print(*b.rhs, kUnary);
      return;
    }
    print(*b.lhs, p);
    out += ' ';
    out += spelling(b.op);
    out += ' ';
    print(*b.rhs, p + 1);
  }

  void node(const Compare& c) {
    print(*c.operands[0], kAdditive);
    for (std::size_t i = 0; i < c.ops.size(); ++i) {
      out += ' ';
      out += spelling(c.ops[i]);
      out += ' ';
      print(*c.operands[i + 1], kAdditive);
    }
  }

  void node(const Call& c) {
    out += c.callee;
    out += '(';
    list(c.args);
    for (std::size_t i = 0; i < c.keywords.size(); ++i) {
      if (i > 0 || !c.args.empty()) out += ", ";
      out += c.keywords[i].name + "=";
      print(*c.keywords[i].value, kConditional);
    }
    out += ')';
  }

  // `lo:hi:step`, each part optional.
  void range(const ExprPtr& lo, const ExprPtr& hi, const ExprPtr& step) {
    if (lo) print(*lo, kConditional);
    out += ':';
    if (hi) print(*hi, kConditional);
    if (step) {
      out += ':';
      print(*step, kConditional);
    }
  }

  void node(const Range& r) { range(r.lo, r.hi, r.step); }

  void node(const MatrixSubscript& m) {
    print(*m.base, kPostfix);
    out += '[';
    print(*m.row, kConditional);
    out += ", ";
    print(*m.col, kConditional);
    out += ']';
  }

  void node(const Index& x) {
    print(*x.base, kPostfix);
    out += '[';
    print(*x.index, kConditional);
    out += ']';
  }

  void node(const Slice& s) {
    print(*s.base, kPostfix);
    out += '[';
    range(s.lo, s.hi, s.step);
    out += ']';
  }

  void node(const Conditional& c) {
    for (std::size_t i = 0; i < c.conditions.size(); ++i) {
      out += i == 0 ? "if " : " elif ";
      print(*c.conditions[i], kOr);
      out += " then ";
      print(*c.values[i], kOr);
    }
    out += " else ";
    // A conditional in else position was parenthesised in the source (the
    // builder folds `else if` into elif), so it keeps its parentheses.
    print(*c.otherwise, c.otherwise->as<Conditional>() ? kOr : kConditional);
  }

  void node(const VectorLit& v) {
    out += '[';
    list(v.elements);
    out += ']';
  }
};

class ProgramPrinter {
 public:
  std::string out;

  void program(const Program& p) {
    for (const std::string& c : p.leading_comments) comment_line(0, c);
    header(p);
    block_body(p.body, 1);
    out += "}\n";
    for (const std::string& c : p.trailing_comments) comment_line(0, c);
  }

 private:
  static std::string param_text(const Param& p) {
    std::string t = p.name + ": " + p.type.base;
    if (p.type.length) t += "[" + *p.type.length + "]";
    return t;
  }

  void header(const Program& p) {
    std::string head = "reward " + p.name + " for " + p.env + "(";
    bool commented = false;
    std::string inline_params;
    for (std::size_t i = 0; i < p.params.size(); ++i) {
      const Param& param = p.params[i];
      commented |= !param.comments.leading.empty() || param.comments.trailing.has_value();
      if (i > 0) inline_params += ", ";
      inline_params += param_text(param);
    }
    if (!commented && head.size() + inline_params.size() + 3 <= kHeaderWidth) {
      out += head + inline_params + ") {\n";
      return;
    }
    out += head + "\n";
    for (const Param& param : p.params) {
      for (const std::string& c : param.comments.leading) comment_line(1, c);
      out += indent(1) + param_text(param) + ",";
      trailing(param.comments);
      out += "\n";
    }
    out += ") {\n";
  }

  void block_body(const Block& b, int level) {
    for (std::size_t i = 0; i < b.statements.size(); ++i) {
      const Stmt& s = b.statements[i];
      if (i > 0 && s.comments.blank_line_before) out += "\n";
      for (const std::string& c : s.comments.leading) comment_line(level, c);
      statement(s, level);
    }
    for (const std::string& c : b.closing_comments) comment_line(level, c);
  }

  void statement(const Stmt& s, int level) {
    out += indent(level);
    if (const auto* let = s.as<LetStmt>()) {
      out += "let " + let->name + " = " + print_expr(*let->value);
    } else if (const auto* c = s.as<ComponentStmt>()) {
      out += "component " + c->name + " = " + print_expr(*c->value);
    } else if (const auto* t = s.as<TotalStmt>()) {
      out += "total = " + print_expr(*t->value);
    } else if (const auto* u = s.as<SuccessStmt>()) {
      out += "success = " + print_expr(*u->value);
    } else if (const auto* i = s.as<IfStmt>()) {
      if_statement(*i, level);
    }
    trailing(s.comments);
    out += "\n";
  }

  void if_statement(const IfStmt& s, int level) {
    for (std::size_t k = 0; k < s.conditions.size(); ++k) {
      out += k == 0 ? "if " : " elif ";
      out += print_expr(*s.conditions[k]) + " {\n";
      block_body(s.blocks[k], level + 1);
      out += indent(level) + "}";
    }
    if (s.else_block) {
      out += " else {\n";
      block_body(*s.else_block, level + 1);
      out += indent(level) + "}";
    }
  }

  void trailing(const Comments& c) {
    if (c.trailing) out += "  #" + *c.trailing;
  }

  void comment_line(int level, const std::string& text) {
    out += indent(level) + "#" + text + "\n";
  }

  static std::string indent(int level) { return std::string(static_cast<std::size_t>(level) * 4, ' '); }
};

}  // namespace

std::string print_expr(const Expr& expr) {
  ExprPrinter p;
  p.print(expr, kConditional);
  return p.out;
}

std::string print_program(const Program& program) {
  ProgramPrinter p;
  p.program(program);
  return p.out;
}

}  // namespace rv::syntax
