#include "compiler/syntax/ast.h"

#include <fmt/format.h>

namespace rv::syntax {

const char* spelling(UnaryOp op) {
  switch (op) {
    case UnaryOp::Neg: return "-";
    case UnaryOp::Plus: return "+";
    case UnaryOp::Not: return "not";
  }
  return "?";
}

const char* spelling(BinaryOp op) {
  switch (op) {
    case BinaryOp::Add: return "+";
    case BinaryOp::Sub: return "-";
    case BinaryOp::Mul: return "*";
    case BinaryOp::Div: return "/";
    case BinaryOp::FloorDiv: return "//";
    case BinaryOp::Mod: return "%";
    case BinaryOp::Pow: return "**";
    case BinaryOp::And: return "and";
    case BinaryOp::Or: return "or";
  }
  return "?";
}

const char* spelling(CompareOp op) {
  switch (op) {
    case CompareOp::Lt: return "<";
    case CompareOp::Le: return "<=";
    case CompareOp::Gt: return ">";
    case CompareOp::Ge: return ">=";
    case CompareOp::Eq: return "==";
    case CompareOp::Ne: return "!=";
  }
  return "?";
}

TypeName type_name(const Type& type) {
  TypeName t;
  std::string text = to_string(type);
  std::size_t bracket = text.find('[');
  t.base = text.substr(0, bracket);
  if (bracket != std::string::npos) t.length = text.substr(bracket + 1, text.size() - bracket - 2);
  return t;
}

bool is_reserved_word(std::string_view word) {
  static constexpr std::string_view kWords[] = {
      "reward", "for", "let", "component", "total", "if", "then", "elif", "else",
      "and", "or", "not", "true", "false", "True", "False", "return"};
  for (std::string_view w : kWords) {
    if (w == word) return true;
  }
  return false;
}

namespace {

bool equal_ptr(const ExprPtr& a, const ExprPtr& b) {
  if (!a || !b) return !a && !b;
  return equal(*a, *b);
}

bool equal_list(const std::vector<ExprPtr>& a, const std::vector<ExprPtr>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!equal_ptr(a[i], b[i])) return false;
  }
  return true;
}

struct EqualNode {
  bool operator()(const NumberLit& a, const NumberLit& b) const {
    return a.text == b.text && a.is_int == b.is_int;
  }
  bool operator()(const BoolLit& a, const BoolLit& b) const { return a.value == b.value; }
  bool operator()(const Name& a, const Name& b) const { return a.name == b.name; }
  bool operator()(const Unary& a, const Unary& b) const {
    return a.op == b.op && equal_ptr(a.operand, b.operand);
  }
  bool operator()(const Binary& a, const Binary& b) const {
    return a.op == b.op && equal_ptr(a.lhs, b.lhs) && equal_ptr(a.rhs, b.rhs);
  }
  bool operator()(const Compare& a, const Compare& b) const {
    return a.ops == b.ops && equal_list(a.operands, b.operands);
  }
  bool operator()(const Call& a, const Call& b) const {
    if (a.callee != b.callee || !equal_list(a.args, b.args) || a.keywords.size() != b.keywords.size()) {
      return false;
    }
    for (std::size_t i = 0; i < a.keywords.size(); ++i) {
      if (a.keywords[i].name != b.keywords[i].name || !equal_ptr(a.keywords[i].value, b.keywords[i].value)) {
        return false;
      }
    }
    return true;
  }
  bool operator()(const Range& a, const Range& b) const {
    return equal_ptr(a.lo, b.lo) && equal_ptr(a.hi, b.hi) && equal_ptr(a.step, b.step);
  }
  bool operator()(const MatrixSubscript& a, const MatrixSubscript& b) const {
    return equal_ptr(a.base, b.base) && equal_ptr(a.row, b.row) && equal_ptr(a.col, b.col);
  }
  bool operator()(const Index& a, const Index& b) const {
    return equal_ptr(a.base, b.base) && equal_ptr(a.index, b.index);
  }
  bool operator()(const Slice& a, const Slice& b) const {
    return equal_ptr(a.base, b.base) && equal_ptr(a.lo, b.lo) && equal_ptr(a.hi, b.hi) && equal_ptr(a.step, b.step);
  }
  bool operator()(const Conditional& a, const Conditional& b) const {
    return equal_list(a.conditions, b.conditions) && equal_list(a.values, b.values) &&
           equal_ptr(a.otherwise, b.otherwise);
  }
  bool operator()(const VectorLit& a, const VectorLit& b) const {
    return equal_list(a.elements, b.elements);
  }
  bool operator()(const ErrorExpr&, const ErrorExpr&) const { return true; }
  template <class A, class B>
  bool operator()(const A&, const B&) const { return false; }
};

bool equal_comments(const Comments& a, const Comments& b) {
  return a.leading == b.leading && a.trailing == b.trailing &&
         a.blank_line_before == b.blank_line_before;
}

bool equal_block(const Block& a, const Block& b);

struct EqualStmt {
  bool operator()(const LetStmt& a, const LetStmt& b) const {
    return a.name == b.name && equal_ptr(a.value, b.value);
  }
  bool operator()(const ComponentStmt& a, const ComponentStmt& b) const {
    return a.name == b.name && equal_ptr(a.value, b.value);
  }
  bool operator()(const TotalStmt& a, const TotalStmt& b) const {
    return equal_ptr(a.value, b.value);
  }
  bool operator()(const SuccessStmt& a, const SuccessStmt& b) const {
    return equal_ptr(a.value, b.value);
  }
  bool operator()(const IfStmt& a, const IfStmt& b) const {
    if (!equal_list(a.conditions, b.conditions) || a.blocks.size() != b.blocks.size()) {
      return false;
    }
    for (std::size_t i = 0; i < a.blocks.size(); ++i) {
      if (!equal_block(a.blocks[i], b.blocks[i])) return false;
    }
    if (a.else_block.has_value() != b.else_block.has_value()) return false;
    return !a.else_block || equal_block(*a.else_block, *b.else_block);
  }
  template <class A, class B>
  bool operator()(const A&, const B&) const { return false; }
};

bool equal_block(const Block& a, const Block& b) {
  if (a.statements.size() != b.statements.size() || a.closing_comments != b.closing_comments) {
    return false;
  }
  for (std::size_t i = 0; i < a.statements.size(); ++i) {
    const Stmt& x = a.statements[i];
    const Stmt& y = b.statements[i];
    if (!equal_comments(x.comments, y.comments) || !std::visit(EqualStmt{}, x.node, y.node)) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool equal(const Expr& a, const Expr& b) { return std::visit(EqualNode{}, a.node, b.node); }

bool equal(const Program& a, const Program& b) {
  if (a.leading_comments != b.leading_comments || a.name != b.name || a.env != b.env ||
      a.trailing_comments != b.trailing_comments || a.params.size() != b.params.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.params.size(); ++i) {
    const Param& x = a.params[i];
    const Param& y = b.params[i];
    if (x.name != y.name || x.type.base != y.type.base || x.type.length != y.type.length ||
        !equal_comments(x.comments, y.comments)) {
      return false;
    }
  }
  return equal_block(a.body, b.body);
}

// ------------------------------------------------------------------ dump

namespace {

class Dumper {
 public:
  std::string out;

  void expr(const Expr& e, int indent) {
    line(indent, std::visit([](const auto& n) { return head(n); }, e.node) +
                     fmt::format("  @{}:{}", e.span.line, e.span.column));
    std::visit([&](const auto& n) { children(n, indent + 1); }, e.node);
  }

  void block(const Block& b, int indent) {
    for (const Stmt& s : b.statements) stmt(s, indent);
  }

  void stmt(const Stmt& s, int indent) {
    if (const auto* let = s.as<LetStmt>()) {
      line(indent, "let " + let->name);
      expr(*let->value, indent + 1);
    } else if (const auto* c = s.as<ComponentStmt>()) {
      line(indent, "component " + c->name);
      expr(*c->value, indent + 1);
    } else if (const auto* t = s.as<TotalStmt>()) {
      line(indent, "total");
      expr(*t->value, indent + 1);
    } else if (const auto* u = s.as<SuccessStmt>()) {
      line(indent, "success");
      expr(*u->value, indent + 1);
    } else if (const auto* i = s.as<IfStmt>()) {
      for (std::size_t k = 0; k < i->conditions.size(); ++k) {
        line(indent, k == 0 ? "if" : "elif");
        expr(*i->conditions[k], indent + 2);
        block(i->blocks[k], indent + 1);
      }
      if (i->else_block) {
        line(indent, "else");
        block(*i->else_block, indent + 1);
      }
    }
  }

 private:
  void line(int indent, const std::string& text) {
    out += std::string(static_cast<std::size_t>(indent) * 2, ' ') + text + "\n";
  }
  static std::string head(const NumberLit& n) { return (n.is_int ? "int " : "float ") + n.text; }
  static std::string head(const BoolLit& b) { return b.value ? "true" : "false"; }
  static std::string head(const Name& n) { return "name " + n.name; }
  static std::string head(const Unary& u) { return std::string("unary ") + spelling(u.op); }
  static std::string head(const Binary& b) { return std::string("binary ") + spelling(b.op); }
  static std::string head(const Compare& c) {
    std::string s = "compare";
    for (CompareOp op : c.ops) s += std::string(" ") + spelling(op);
    return s;
  }
  static std::string head(const Call& c) { return "call " + c.callee; }
  static std::string head(const Index&) { return "index"; }
  static std::string head(const MatrixSubscript&) { return "subscript2"; }
  static std::string head(const Range& r) {
    return std::string("range") + (r.lo ? " lo" : "") + (r.hi ? " hi" : "") + (r.step ? " step" : "");
  }
  static std::string head(const Slice& s) {
    return std::string("slice") + (s.lo ? " lo" : "") + (s.hi ? " hi" : "") + (s.step ? " step" : "");
  }
  static std::string head(const Conditional&) { return "conditional"; }
  static std::string head(const VectorLit& v) {
    return "vector " + std::to_string(v.elements.size());
  }
  static std::string head(const ErrorExpr&) { return "error"; }

  void all(const std::vector<ExprPtr>& list, int indent) {
    for (const ExprPtr& e : list) expr(*e, indent);
  }
  void children(const NumberLit&, int) {}
  void children(const BoolLit&, int) {}
  void children(const Name&, int) {}
  void children(const ErrorExpr&, int) {}
  void children(const Unary& u, int i) { expr(*u.operand, i); }
  void children(const Binary& b, int i) {
    expr(*b.lhs, i);
    expr(*b.rhs, i);
  }
  void children(const Compare& c, int i) { all(c.operands, i); }
  void children(const Call& c, int i) {
    all(c.args, i);
    for (const Keyword& k : c.keywords) {
      out += std::string(static_cast<std::size_t>(i) * 2, ' ') + k.name + "=\n";
      expr(*k.value, i + 1);
    }
  }
  void children(const Range& r, int i) {
    for (const ExprPtr* e : {&r.lo, &r.hi, &r.step}) {
      if (*e) expr(**e, i);
    }
  }
  void children(const MatrixSubscript& m, int i) {
    expr(*m.base, i);
    expr(*m.row, i);
    expr(*m.col, i);
  }
  void children(const Index& x, int i) {
    expr(*x.base, i);
    expr(*x.index, i);
  }
  void children(const Slice& s, int i) {
    expr(*s.base, i);
    if (s.lo) expr(*s.lo, i);
    if (s.hi) expr(*s.hi, i);
    if (s.step) expr(*s.step, i);
  }
  void children(const Conditional& c, int i) {
    for (std::size_t k = 0; k < c.conditions.size(); ++k) {
      expr(*c.conditions[k], i);
      expr(*c.values[k], i);
    }
    expr(*c.otherwise, i);
  }
  void children(const VectorLit& v, int i) { all(v.elements, i); }
};

}  // namespace

std::string dump(const Program& program) {
  Dumper d;
  d.out = "reward " + program.name + " for " + program.env + "\n";
  for (const Param& p : program.params) {
    d.out += "  param " + p.name + ": " + p.type.base +
             (p.type.length ? "[" + *p.type.length + "]" : "") + "\n";
  }
  d.block(program.body, 1);
  return d.out;
}

// ------------------------------------------------------------------ clone

namespace {

ExprPtr clone_ptr(const ExprPtr& e) { return e ? clone(*e) : nullptr; }

std::vector<ExprPtr> clone_list(const std::vector<ExprPtr>& list) {
  std::vector<ExprPtr> out;
  out.reserve(list.size());
  for (const ExprPtr& e : list) out.push_back(clone(*e));
  return out;
}

struct CloneNode {
  using Node = decltype(Expr::node);
  Node operator()(const NumberLit& n) const { return n; }
  Node operator()(const BoolLit& n) const { return n; }
  Node operator()(const Name& n) const { return n; }
  Node operator()(const ErrorExpr& n) const { return n; }
  Node operator()(const Unary& u) const { return Unary{u.op, clone_ptr(u.operand)}; }
  Node operator()(const Binary& b) const {
    return Binary{b.op, clone_ptr(b.lhs), clone_ptr(b.rhs)};
  }
  Node operator()(const Compare& c) const { return Compare{clone_list(c.operands), c.ops}; }
  Node operator()(const Call& c) const {
    Call out{c.callee, c.callee_span, clone_list(c.args), {}};
    for (const Keyword& k : c.keywords) out.keywords.push_back(Keyword{k.name, k.span, clone_ptr(k.value)});
    return out;
  }
  Node operator()(const Range& r) const { return Range{clone_ptr(r.lo), clone_ptr(r.hi), clone_ptr(r.step)}; }
  Node operator()(const MatrixSubscript& m) const {
    return MatrixSubscript{clone_ptr(m.base), clone_ptr(m.row), clone_ptr(m.col)};
  }
  Node operator()(const Index& x) const { return Index{clone_ptr(x.base), clone_ptr(x.index)}; }
  Node operator()(const Slice& s) const {
    return Slice{clone_ptr(s.base), clone_ptr(s.lo), clone_ptr(s.hi), clone_ptr(s.step)};
  }
  Node operator()(const Conditional& c) const {
    return Conditional{clone_list(c.conditions), clone_list(c.values), clone_ptr(c.otherwise)};
  }
  Node operator()(const VectorLit& v) const { return VectorLit{clone_list(v.elements)}; }
};

}  // namespace

ExprPtr clone(const Expr& expr) {
  auto out = std::make_unique<Expr>();
  out->span = expr.span;
  out->depth = expr.depth;
  out->node = std::visit(CloneNode{}, expr.node);
  return out;
}

}  // namespace rv::syntax
