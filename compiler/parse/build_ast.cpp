#include "compiler/parse/build_ast.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdlib>

#include "compiler/builtins/library_names.h"
#include "compiler/support/text.h"
#include "compiler/syntax/printer.h"

namespace rv {

namespace {

using RP = rvgen::RewardParser;
using namespace syntax;

// A token's width in code points, from its character indices (its text
// would be converted from UTF-32 and copied on every call); EOF's is that
// of its text `<EOF>`.
uint32_t token_width(const antlr4::Token* t) {
  if (t->getType() == antlr4::Token::EOF) return static_cast<uint32_t>(utf8_length(t->getText()));
  return static_cast<uint32_t>(t->getStopIndex() - t->getStartIndex() + 1);
}

SourceSpan token_span(const antlr4::Token* t) {
  auto line = static_cast<uint32_t>(t->getLine());
  auto col = static_cast<uint32_t>(t->getCharPositionInLine()) + 1;
  return SourceSpan{line, col, line, col + std::max<uint32_t>(token_width(t), 1)};
}

// The builder runs only on trees without syntax errors, whose children are
// in the order their rule gives. The expression rules reach them by
// position: ANTLR's generated accessors search the children with a
// dynamic_cast per child on every call, which was a quarter of the parse
// time of the paper's programs.
template <class Rule>
Rule* rule_at(antlr4::ParserRuleContext* ctx, std::size_t i) {
  return static_cast<Rule*>(ctx->children[i]);
}

antlr4::Token* token_at(antlr4::ParserRuleContext* ctx, std::size_t i) {
  return static_cast<antlr4::tree::TerminalNode*>(ctx->children[i])->getSymbol();
}

SourceSpan ctx_span(antlr4::ParserRuleContext* ctx) {
  return SourceSpan::cover(token_span(ctx->getStart()), token_span(ctx->getStop()));
}

// Height of a node from its direct children (which already know theirs).
struct ChildDepth {
  static int of(const ExprPtr& e) { return e ? e->depth : 0; }
  static int of(const std::vector<ExprPtr>& list) {
    int d = 0;
    for (const ExprPtr& e : list) d = std::max(d, e->depth);
    return d;
  }
  int operator()(const Unary& u) const { return of(u.operand); }
  int operator()(const Binary& b) const { return std::max(of(b.lhs), of(b.rhs)); }
  // A chain of n comparisons becomes n - 1 nested `and`s when checked.
  int operator()(const Compare& c) const {
    return of(c.operands) + static_cast<int>(c.ops.size()) - 1;
  }
  // The checker writes matrix operations out a few levels deep.
  int operator()(const Call& c) const {
    int d = of(c.args);
    for (const Keyword& k : c.keywords) d = std::max(d, of(k.value));
    return d + (c.keywords.empty() ? 0 : 2);
  }
  int operator()(const Range& r) const { return std::max({of(r.lo), of(r.hi), of(r.step)}); }
  int operator()(const MatrixSubscript& m) const { return std::max({of(m.base), of(m.row), of(m.col)}) + 2; }
  int operator()(const Index& x) const { return std::max(of(x.base), of(x.index)); }
  int operator()(const Slice& s) const { return std::max({of(s.base), of(s.lo), of(s.hi)}); }
  // Each elif arm becomes one more nested select when checked.
  int operator()(const Conditional& c) const {
    return std::max({of(c.conditions), of(c.values), of(c.otherwise)}) +
           static_cast<int>(c.conditions.size()) - 1;
  }
  int operator()(const VectorLit& v) const { return of(v.elements); }
  template <class T>
  int operator()(const T&) const { return 0; }
};

template <class Node>
ExprPtr make(SourceSpan span, Node node) {
  auto e = std::make_unique<Expr>();
  e->span = span;
  e->node = std::move(node);
  e->depth = 1 + std::visit(ChildDepth{}, e->node);
  if (e->depth > kMaxTreeDepth) throw TreeTooDeep{span};
  return e;
}

std::string comment_text(const antlr4::Token* t) {
  std::string s = t->getText().substr(1);  // drop '#'
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  return s;
}

// "1." -> "1.0", ".5" -> "0.5", "2E+3" -> "2e3", "007" -> "7".
std::string canonical_number(std::string text, bool is_int) {
  if (is_int) {
    std::size_t nz = text.find_first_not_of('0');
    return nz == std::string::npos ? "0" : text.substr(nz);
  }
  for (char& c : text) {
    if (c == 'E') c = 'e';
  }
  if (auto plus = text.find("e+"); plus != std::string::npos) text.erase(plus + 1, 1);
  if (text[0] == '.') text.insert(0, "0");
  if (auto dot = text.find('.'); dot != std::string::npos) {
    if (dot + 1 == text.size() || text[dot + 1] == 'e') text.insert(dot + 1, "0");
  }
  return text;
}

class AstBuilder {
 public:
  AstBuilder(antlr4::CommonTokenStream& tokens, Diagnostics& diags) : diags_(diags) {
    for (antlr4::Token* t : tokens.getTokens()) {
      if (t->getType() == RP::COMMENT) comments_.push_back(t);
    }
  }

  /// program : REWARD name=IDENT FOR env=IDENT LPAREN paramList? RPAREN block EOF ;
  Program program(RP::ProgramContext* ctx) {
    Program p;
    p.leading_comments = texts(take_before(ctx->REWARD()->getSymbol()->getTokenIndex()));
    p.name = ctx->name->getText();
    p.name_span = token_span(ctx->name);
    p.env = ctx->env->getText();
    p.env_span = token_span(ctx->env);
    if (RP::ParamListContext* list = ctx->paramList()) {
      std::size_t end = ctx->RPAREN()->getSymbol()->getTokenIndex();
      std::vector<RP::ParamContext*> params = list->param();
      for (std::size_t i = 0; i < params.size(); ++i) {
        std::size_t next = i + 1 < params.size() ? params[i + 1]->getStart()->getTokenIndex() : end;
        p.params.push_back(param(params[i], next));
      }
    }
    p.body = block(ctx->block());
    p.trailing_comments = texts(take_before(ctx->EOF()->getSymbol()->getTokenIndex()));
    return p;
  }

 private:
  Diagnostics& diags_;
  std::vector<antlr4::Token*> comments_;
  std::size_t next_comment_ = 0;

  // ---------------------------------------------------------------- comments

  std::vector<antlr4::Token*> take_before(std::size_t token_index) {
    std::vector<antlr4::Token*> out;
    while (next_comment_ < comments_.size() &&
           comments_[next_comment_]->getTokenIndex() < token_index) {
      out.push_back(comments_[next_comment_++]);
    }
    return out;
  }

  // The comment that follows `last` on the same line (and before `limit`).
  std::optional<std::string> take_trailing(const antlr4::Token* last, std::size_t limit) {
    if (next_comment_ < comments_.size()) {
      antlr4::Token* c = comments_[next_comment_];
      if (c->getLine() == last->getLine() && c->getTokenIndex() < limit) {
        ++next_comment_;
        return comment_text(c);
      }
    }
    return std::nullopt;
  }

  static std::vector<std::string> texts(const std::vector<antlr4::Token*>& tokens) {
    std::vector<std::string> out;
    for (antlr4::Token* t : tokens) out.push_back(comment_text(t));
    return out;
  }

  // ---------------------------------------------------------------- header

  /// param : IDENT COLON typeName ;
  /// typeName : dotted (LBRACKET (length=typeLength (COMMA cols=typeLength)?)? RBRACKET)? ;
  Param param(RP::ParamContext* ctx, std::size_t next_index) {
    Param p;
    p.comments.leading = texts(take_before(ctx->getStart()->getTokenIndex()));
    p.name = ctx->IDENT()->getText();
    p.name_span = token_span(ctx->IDENT()->getSymbol());
    RP::TypeNameContext* t = ctx->typeName();
    p.type.base = t->dotted()->getText();
    p.type.span = ctx_span(t);
    if (t->LBRACKET()) {
      p.type.length = t->length ? t->length->getText() : "";
      if (t->cols) *p.type.length += ", " + t->cols->getText();
    }
    p.comments.trailing = take_trailing(ctx->getStop(), next_index);  // after the comma too
    return p;
  }

  // ---------------------------------------------------------------- statements

  /// block : LBRACE statement* RBRACE ;
  Block block(RP::BlockContext* ctx) {
    Block b;
    b.span = ctx_span(ctx);
    std::size_t prev_line = ctx->LBRACE()->getSymbol()->getLine();
    for (RP::StatementContext* s : ctx->statement()) {
      std::optional<Stmt> stmt = statement(s, prev_line, b.statements.empty());
      prev_line = s->getStop()->getLine();
      if (stmt) b.statements.push_back(std::move(*stmt));
    }
    b.closing_comments = texts(take_before(ctx->RBRACE()->getSymbol()->getTokenIndex()));
    return b;
  }

  /// statement : (letStmt | componentStmt | totalStmt | ifStmt | assignStmt | returnStmt) SEMI? ;
  std::optional<Stmt> statement(RP::StatementContext* ctx, std::size_t prev_line, bool first) {
    Stmt s;
    s.span = ctx_span(ctx);
    std::vector<antlr4::Token*> leading = take_before(ctx->getStart()->getTokenIndex());
    std::size_t first_line = leading.empty() ? ctx->getStart()->getLine() : leading[0]->getLine();
    s.comments.blank_line_before = !first && first_line > prev_line + 1;
    s.comments.leading = texts(leading);
    std::size_t limit = ctx->getStop()->getTokenIndex() + 2;  // a comment right after the stop
    if (RP::IfStmtContext* i = ctx->ifStmt()) {
      s.node = if_stmt(i);
    } else if (RP::ReturnStmtContext* r = ctx->returnStmt()) {
      return_stmt(r);
      take_before(ctx->getStop()->getTokenIndex() + 1);
      return std::nullopt;
    } else {
      s.node = simple_stmt(ctx);
      // Comments inside a multi-line expression move above the statement.
      for (const std::string& c : texts(take_before(ctx->getStop()->getTokenIndex())))
        s.comments.leading.push_back(c);
    }
    s.comments.trailing = take_trailing(ctx->getStop(), limit);
    return s;
  }

  decltype(Stmt::node) simple_stmt(RP::StatementContext* ctx) {
    if (RP::LetStmtContext* l = ctx->letStmt()) {
      /// letStmt : LET IDENT ASSIGN expr ;
      return LetStmt{l->IDENT()->getText(), token_span(l->IDENT()->getSymbol()), expr(l->expr())};
    }
    if (RP::ComponentStmtContext* c = ctx->componentStmt()) {
      /// componentStmt : COMPONENT IDENT ASSIGN expr ;
      return ComponentStmt{c->IDENT()->getText(), token_span(c->IDENT()->getSymbol()),
                           expr(c->expr())};
    }
    if (RP::TotalStmtContext* t = ctx->totalStmt()) {
      /// totalStmt : TOTAL ASSIGN expr ;
      return TotalStmt{expr(t->expr())};
    }
    if (RP::ReservedStmtContext* r = ctx->reservedStmt()) return reserved_stmt(r);
    if (RP::AccumulateStmtContext* a = ctx->accumulateStmt()) return accumulate_stmt(a);
    RP::AssignStmtContext* a = ctx->assignStmt();
    if (a->IDENT()->getText() == "success" && !a->element) {
      /// assignStmt : IDENT ASSIGN expr ; with IDENT `success`
      return SuccessStmt{expr(a->value), token_span(a->IDENT()->getSymbol())};
    }
    return assign_stmt(a);
  }

  /// reservedStmt : LET word=(REWARD | TOTAL | COMPONENT) ASSIGN expr | word=REWARD ASSIGN expr ;
  /// (error production: a keyword as a name). Kept as a `let` of a name no
  /// program can use, so the rest is checked.
  LetStmt reserved_stmt(RP::ReservedStmtContext* ctx) {
    std::string word = ctx->word->getText();
    SourceSpan at = token_span(ctx->word);
    Diagnostic& d = diags_.error("RV0113", at, "`" + word + "` is a keyword, not a name");
    if (word == "total" || word == "reward") {
      d.help(ctx->LET() || word == "reward"
                 ? "the reward is `total = ...` (or, without `total`, the sum of the components); a running "
                   "sum is written as components: `component NAME = ...` for each term"
                 : "write `total = ...`");
    } else {
      d.help("choose another name, such as `" + word + "_value`");
    }
    LetStmt let{word + "'", at, expr(ctx->expr())};
    let.from_assignment = true;
    return let;
  }

  /// accumulateStmt : (IDENT | TOTAL | REWARD) op=(+= | -= | *= | /=) expr ;  (error production)
  // Kept as a `let` of a name no program can use, so its expression is
  // still checked.
  LetStmt accumulate_stmt(RP::AccumulateStmtContext* ctx) {
    antlr4::Token* target = ctx->getStart();
    std::string name = target->getText(), op = ctx->op->getText();
    SourceSpan at = SourceSpan::cover(token_span(target), token_span(ctx->op));
    Diagnostic& d = diags_.error("RV0114", at, "`" + name + " " + op + " ...`: names cannot be updated");
    if (op == "+=" || op == "-=") {
      d.help("a reward built up term by term is a list of components: `component NAME = " +
             std::string(op == "-=" ? "-" : "") + "...` for each term; the total sums them");
    } else {
      d.help("define a new name for the result: `let " + (name == "total" ? std::string("scaled") : name + "_2") +
             " = " + name + " " + op.substr(0, 1) + " ...`");
    }
    d.note("names are defined once and cannot be reassigned");
    LetStmt let{name + op + std::to_string(target->getLine()), at, expr(ctx->expr())};
    let.from_assignment = true;
    return let;
  }

  /// assignStmt : IDENT ASSIGN expr ;   (error production)
  LetStmt assign_stmt(RP::AssignStmtContext* ctx) {
    std::string name = ctx->IDENT()->getText();
    SourceSpan at = token_span(ctx->IDENT()->getSymbol());
    if (ctx->element) {  // `v[2] = 0.0`, or a dictionary's `d["speed"] = ...`
      std::string i = ctx->element->getText();
      bool integer = !i.empty() && i.find_first_not_of("-0123456789") == std::string::npos;
      if (!integer) {
        diags_.error("RV0101", token_span(ctx->LBRACKET()->getSymbol()), "unexpected `[`")
            .help("there are no dictionaries; define each reward term with `component NAME = ...`");
        LetStmt let{name + "[" + i + "]", at, expr(ctx->value)};
        let.from_assignment = true;
        return let;
      }
      diags_.error("RV0106", SourceSpan::cover(at, ctx_span(ctx->element)), "`" + name + "[" + i + "] = ...`: vectors are values, not storage")
          .help("write a new vector with the element replaced: `let " + name + "_2 = with_element(" + name + ", " + i + ", ...)`")
          .note("names are defined once and cannot be reassigned");
      LetStmt let{name + "[" + i + "]", at, expr(ctx->value)};
      let.from_assignment = true;
      return let;
    }
    diags_.error("RV0106", at, "`" + name + " = ...` assigns without `let`")
        .suggest("let " + name, "introduce the name with `let " + name + " = ...` (or `component " +
                                    name + " = ...` for a reward term)")
        .note("names are defined once and cannot be reassigned");
    LetStmt let{name, at, expr(ctx->value)};
    let.from_assignment = true;
    return let;
  }

  /// returnStmt : RETURN (returnItem (COMMA returnItem)*)? ;   (error production)
  /// returnItem : expr | dictLiteral | word=(REWARD | TOTAL) ;
  /// dictLiteral : LBRACE (dictEntry (COMMA dictEntry)* COMMA?)? RBRACE ;
  void return_stmt(RP::ReturnStmtContext* ctx) {
    Diagnostic& d = diags_.error("RV0107", token_span(ctx->RETURN()->getSymbol()), "there is no `return`");
    std::vector<std::string> lines;
    std::optional<std::string> total;
    for (RP::ReturnItemContext* item : ctx->returnItem()) {
      if (RP::DictLiteralContext* dict = item->dictLiteral()) {
        for (RP::DictEntryContext* e : dict->dictEntry()) {
          std::string key = e->key->getText();
          if (key.size() >= 2 && (key[0] == '"' || key[0] == '\'')) key = key.substr(1, key.size() - 2);
          lines.push_back("component " + identifier_from(key) + " = " + print_expr(*expr(e->expr())));
        }
      } else if (!total && item->expr()) {
        total = print_expr(*expr(item->expr()));
      }
    }
    if (!lines.empty()) {
      std::string text;
      for (const std::string& l : lines) text += "\n    " + l;
      d.help("the terms of a reward are its components; write them as" + text +
             (total ? "\nand drop the returned total: without `total` the reward is their sum" : ""));
    } else if (total && ctx->returnItem().size() > 1) {
      d.help("write `total = " + *total + "`; the terms of the reward are its `component` statements");
    } else if (total) {
      d.help("write `total = " + *total + "`, or omit `total` to sum the components");
    } else {
      d.help("define the reward with `total = ...`, or omit `total` to sum the components");
    }
  }

  // A dictionary key as a component name: `"lane keeping"` -> lane_keeping.
  static std::string identifier_from(const std::string& key) {
    std::string out;
    for (char c : key) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    if (out.empty() || std::isdigit(static_cast<unsigned char>(out[0]))) out = "term_" + out;
    return out;
  }

  /// ifStmt : IF expr block elifClause* elseClause? ;
  /// elifClause : (ELIF | ELSE IF) expr block ;
  /// elseClause : ELSE block ;
  IfStmt if_stmt(RP::IfStmtContext* ctx) {
    IfStmt s;
    s.conditions.push_back(expr(ctx->expr()));
    s.blocks.push_back(block(ctx->block()));
    for (RP::ElifClauseContext* e : ctx->elifClause()) {
      s.conditions.push_back(expr(e->expr()));
      s.blocks.push_back(block(e->block()));
    }
    if (RP::ElseClauseContext* e = ctx->elseClause()) s.else_block = block(e->block());
    // Each branch becomes one more nested select of every name it defines.
    if (s.conditions.size() > static_cast<std::size_t>(kMaxTreeDepth)) {
      throw TreeTooDeep{token_span(ctx->IF()->getSymbol())};
    }
    return s;
  }

  // ---------------------------------------------------------------- expressions

  /// expr : IF expr THEN expr (ELIF expr THEN expr)* ELSE expr   # ifExpr
  ///      | orExpr (IF orExpr ELSE expr)?                        # plainExpr
  ExprPtr expr(RP::ExprContext* ctx) {
    if (ctx->getStart()->getType() == RP::IF) return if_expr(static_cast<RP::IfExprContext*>(ctx));
    auto* p = static_cast<RP::PlainExprContext*>(ctx);
    ExprPtr value = or_expr(rule_at<RP::OrExprContext>(p, 0));
    if (p->children.size() == 1) return value;
    Conditional c;
    c.conditions.push_back(or_expr(p->orExpr(1)));
    c.values.push_back(std::move(value));
    c.otherwise = expr(p->expr());
    ExprPtr out = make(ctx_span(ctx), std::move(c));
    diags_.error("RV0108", token_span(p->IF()->getSymbol()),
                 "Python-style conditional expression")
        .suggest(print_expr(*out), "write `" + print_expr(*out) + "`");
    return out;
  }

  ExprPtr if_expr(RP::IfExprContext* ctx) {
    std::vector<RP::ExprContext*> parts = ctx->expr();
    Conditional c;
    for (std::size_t i = 0; i + 1 < parts.size(); i += 2) {
      c.conditions.push_back(expr(parts[i]));
      c.values.push_back(expr(parts[i + 1]));
    }
    RP::ExprContext* last = parts.back();
    c.otherwise = expr(last);
    if (dynamic_cast<RP::IfExprContext*>(last)) {  // `else if`: fold into elif
      auto& inner = std::get<Conditional>(c.otherwise->node);
      for (auto& e : inner.conditions) c.conditions.push_back(std::move(e));
      for (auto& e : inner.values) c.values.push_back(std::move(e));
      ExprPtr rest = std::move(inner.otherwise);
      c.otherwise = std::move(rest);
    }
    return make(ctx_span(ctx), std::move(c));
  }

  // Folds `first (op next)*` left to right (operands at the even
  // positions, operator tokens between them); `op_of` maps a token to a
  // BinaryOp.
  template <class Operand, class Build, class OpOf>
  ExprPtr fold_left(antlr4::ParserRuleContext* ctx, Build build, OpOf op_of) {
    ExprPtr acc = build(rule_at<Operand>(ctx, 0));
    for (std::size_t i = 2; i < ctx->children.size(); i += 2) {
      BinaryOp op = op_of(token_at(ctx, i - 1));
      ExprPtr rhs = build(rule_at<Operand>(ctx, i));
      SourceSpan span = SourceSpan::cover(acc->span, rhs->span);
      acc = make(span, Binary{op, std::move(acc), std::move(rhs)});
    }
    return acc;
  }

  BinaryOp logical_op(antlr4::Token* t, BinaryOp op, const char* word) {
    if (t->getType() == RP::C_AND || t->getType() == RP::C_OR) {
      diags_.error("RV0105", token_span(t), "`" + t->getText() + "` is not an operator here")
          .suggest(word, std::string("write `") + word + "`");
    }
    return op;
  }

  /// orExpr : andExpr ((OR | C_OR) andExpr)* ;
  ExprPtr or_expr(RP::OrExprContext* ctx) {
    return fold_left<RP::AndExprContext>(
        ctx, [&](RP::AndExprContext* c) { return and_expr(c); },
        [&](antlr4::Token* t) { return logical_op(t, BinaryOp::Or, "or"); });
  }

  /// andExpr : notExpr ((AND | C_AND) notExpr)* ;
  ExprPtr and_expr(RP::AndExprContext* ctx) {
    return fold_left<RP::NotExprContext>(
        ctx, [&](RP::NotExprContext* c) { return not_expr(c); },
        [&](antlr4::Token* t) { return logical_op(t, BinaryOp::And, "and"); });
  }

  /// notExpr : (NOT | C_NOT) notExpr | comparison ;
  ExprPtr not_expr(RP::NotExprContext* ctx) {
    if (ctx->children.size() == 1) return comparison(rule_at<RP::ComparisonContext>(ctx, 0));
    antlr4::Token* op = token_at(ctx, 0);
    if (op->getType() == RP::C_NOT) {
      diags_.error("RV0105", token_span(op), "`!` is not an operator here")
          .suggest("not ", "write `not`");
    }
    return make(ctx_span(ctx), Unary{UnaryOp::Not, not_expr(rule_at<RP::NotExprContext>(ctx, 1))});
  }

  /// comparison : additive (compareOp additive)* ;
  ExprPtr comparison(RP::ComparisonContext* ctx) {
    if (ctx->children.size() == 1) return additive(rule_at<RP::AdditiveContext>(ctx, 0));
    Compare c;
    for (std::size_t i = 0; i < ctx->children.size(); i += 2) {
      c.operands.push_back(additive(rule_at<RP::AdditiveContext>(ctx, i)));
      if (i + 1 < ctx->children.size()) {
        c.ops.push_back(compare_op(rule_at<RP::CompareOpContext>(ctx, i + 1)));
      }
    }
    return make(ctx_span(ctx), std::move(c));
  }

  static CompareOp compare_op(RP::CompareOpContext* ctx) {
    switch (ctx->getStart()->getType()) {
      case RP::LT: return CompareOp::Lt;
      case RP::LE: return CompareOp::Le;
      case RP::GT: return CompareOp::Gt;
      case RP::GE: return CompareOp::Ge;
      case RP::EQ: return CompareOp::Eq;
      default: return CompareOp::Ne;
    }
  }

  /// additive : multiplicative ((PLUS | MINUS) multiplicative)* ;
  ExprPtr additive(RP::AdditiveContext* ctx) {
    return fold_left<RP::MultiplicativeContext>(
        ctx, [&](RP::MultiplicativeContext* c) { return multiplicative(c); },
        [](antlr4::Token* t) { return t->getType() == RP::PLUS ? BinaryOp::Add : BinaryOp::Sub; });
  }

  /// multiplicative : unary ((STAR | SLASH | DSLASH | PERCENT) unary)* ;
  ExprPtr multiplicative(RP::MultiplicativeContext* ctx) {
    return fold_left<RP::UnaryContext>(
        ctx, [&](RP::UnaryContext* c) { return unary(c); },
        [](antlr4::Token* t) {
          switch (t->getType()) {
            case RP::STAR: return BinaryOp::Mul;
            case RP::SLASH: return BinaryOp::Div;
            case RP::DSLASH: return BinaryOp::FloorDiv;
            default: return BinaryOp::Mod;
          }
        });
  }

  /// unary : (MINUS | PLUS) unary | power ;
  ExprPtr unary(RP::UnaryContext* ctx) {
    if (ctx->children.size() == 1) return power(rule_at<RP::PowerContext>(ctx, 0));
    UnaryOp op = token_at(ctx, 0)->getType() == RP::MINUS ? UnaryOp::Neg : UnaryOp::Plus;
    return make(ctx_span(ctx), Unary{op, unary(rule_at<RP::UnaryContext>(ctx, 1))});
  }

  /// power : postfix ((POW | CARET) unary)? ;
  ExprPtr power(RP::PowerContext* ctx) {
    ExprPtr base = postfix(rule_at<RP::PostfixContext>(ctx, 0));
    if (ctx->children.size() == 1) return base;
    antlr4::Token* op = token_at(ctx, 1);
    if (op->getType() == RP::CARET) {
      diags_.error("RV0105", token_span(op), "`^` is not an operator here")
          .suggest("**", "write `**` for a power");
    }
    ExprPtr exponent = unary(rule_at<RP::UnaryContext>(ctx, 2));
    return make(ctx_span(ctx), Binary{BinaryOp::Pow, std::move(base), std::move(exponent)});
  }

  /// postfix : primary (LBRACKET subscript (COMMA subscript)* RBRACKET)* ;
  /// subscript : expr # indexSubscript | lo=expr? COLON hi=expr? # sliceSubscript | ELLIPSIS # ellipsisSubscript ;
  ExprPtr postfix(RP::PostfixContext* ctx) {
    ExprPtr acc = primary(rule_at<RP::PrimaryContext>(ctx, 0));
    std::vector<RP::SubscriptContext*> group;
    for (std::size_t i = 1; i < ctx->children.size(); ++i) {
      if (auto* sub = dynamic_cast<RP::SubscriptContext*>(ctx->children[i])) {
        group.push_back(sub);
      } else if (token_at(ctx, i)->getType() == RP::RBRACKET) {
        acc = subscripted(std::move(acc), group, token_at(ctx, i));
        group.clear();
      }
    }
    return acc;
  }

  // `base[s]`, or `base[r, c]` for a matrix. Whether two subscripts fit is
  // a question of the base's type, so the checker answers it (a leading `:`
  // on a vector is a batch dimension, RV0111). `...` and a third subscript
  // fit nothing and are reported here; a leading `...` is dropped.
  ExprPtr subscripted(ExprPtr base, const std::vector<RP::SubscriptContext*>& subs, antlr4::Token* close) {
    SourceSpan span = SourceSpan::cover(base->span, token_span(close));
    std::size_t first = 0;
    bool ellipsis = dynamic_cast<RP::EllipsisSubscriptContext*>(subs[0]) != nullptr;
    if (subs.size() > 1 && ellipsis) {
      std::string base_text = print_expr(*base);
      std::string rest = subs[1]->getText();
      diags_.error("RV0111", ctx_span(subs[0]), "a program sees one environment: there is no batch dimension")
          .suggest(base_text + "[" + rest + "]", "write `" + base_text + "[" + rest + "]`")
          .note("the reward is evaluated for each environment on its own; batching is revolvec's job");
      first = 1;
    } else if (subs.size() > 2) {
      diags_.error("RV0111", ctx_span(subs[2]), "a subscript takes at most two indices or slices")
          .help("vectors take one (`v[2]`, `v[0:3]`) and matrices two (`m[1, 2]`, `m[:, 0]`)");
      return make(span, ErrorExpr{});
    } else if (subs.size() == 2) {
      return make(span, MatrixSubscript{std::move(base), subscript(subs[0]), subscript(subs[1])});
    }
    RP::SubscriptContext* sub = subs[first];
    if (auto* s = dynamic_cast<RP::SliceSubscriptContext*>(sub)) {
      ExprPtr lo = s->lo ? expr(s->lo) : nullptr;
      ExprPtr hi = s->hi ? expr(s->hi) : nullptr;
      ExprPtr step = s->step ? expr(s->step) : nullptr;
      return make(span, Slice{std::move(base), std::move(lo), std::move(hi), std::move(step)});
    }
    if (dynamic_cast<RP::EllipsisSubscriptContext*>(sub)) {
      diags_.error("RV0111", ctx_span(sub), "`...` has no meaning here: a program sees one environment")
          .help("index the vector itself, as `v[2]` or `v[0:3]`");
      return make(span, ErrorExpr{});
    }
    return make(span, Index{std::move(base), expr(static_cast<RP::IndexSubscriptContext*>(sub)->expr())});
  }

  // One subscript of `m[r, c]`: an index expression or a Range.
  ExprPtr subscript(RP::SubscriptContext* sub) {
    SourceSpan span = ctx_span(sub);
    if (auto* s = dynamic_cast<RP::SliceSubscriptContext*>(sub)) {
      return make(span, Range{s->lo ? expr(s->lo) : nullptr, s->hi ? expr(s->hi) : nullptr,
                              s->step ? expr(s->step) : nullptr});
    }
    if (dynamic_cast<RP::EllipsisSubscriptContext*>(sub)) {
      diags_.error("RV0111", span, "`...` has no meaning here: a program sees one environment")
          .help("index the matrix itself, as `m[1, 2]` or `m[:, 0]`");
      return make(span, ErrorExpr{});
    }
    return expr(static_cast<RP::IndexSubscriptContext*>(sub)->expr());
  }

  // The alternative is told by the first token: each starts differently.
  ExprPtr primary(RP::PrimaryContext* ctx) {
    SourceSpan span = ctx_span(ctx);
    switch (ctx->getStart()->getType()) {
      case RP::INT: return int_literal(static_cast<RP::IntLiteralContext*>(ctx), span);
      case RP::NUMBER: return float_literal(static_cast<RP::FloatLiteralContext*>(ctx), span);
      case RP::BAD_NUMBER: return bad_number(static_cast<RP::BadNumberContext*>(ctx), span);
      case RP::STRING:
        diags_.error("RV0110", span, "there are no strings in reward programs")
            .help("a dictionary of reward terms is written as components: `component NAME = ...`");
        return make(span, ErrorExpr{});
      case RP::TRUE: return make(span, BoolLit{true});
      case RP::FALSE: return make(span, BoolLit{false});
      case RP::LPAREN: {
        ExprPtr inner = expr(rule_at<RP::ExprContext>(ctx, 1));
        inner->span = span;
        return inner;
      }
      case RP::LBRACKET: {  // [ argList? ]
        VectorLit lit;
        if (ctx->children.size() == 3) lit.elements = args(rule_at<RP::ArgListContext>(ctx, 1));
        return make(span, std::move(lit));
      }
      default: return name_or_call(static_cast<RP::NameOrCallContext*>(ctx), span);
    }
  }

  /// primary : INT
  ExprPtr int_literal(RP::IntLiteralContext* ctx, SourceSpan span) {
    std::string text = ctx->INT()->getText();
    NumberLit n{canonical_number(text, true), true};
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n.int_value);
    if (ec != std::errc()) {
      double approx = std::strtod(text.c_str(), nullptr);
      diags_.error("RV0103", span, "integer literal `" + text + "` does not fit in 64 bits")
          .help("write it as a float, such as `" + format_double(approx) + "`");
      return make(span, ErrorExpr{});
    }
    n.value = static_cast<double>(n.int_value);
    return make(span, std::move(n));
  }

  /// primary : NUMBER
  ExprPtr float_literal(RP::FloatLiteralContext* ctx, SourceSpan span) {
    std::string text = ctx->NUMBER()->getText();
    NumberLit n{canonical_number(text, false), false};
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n.value);
    if (ec != std::errc() || end != text.data() + text.size()) {
      bool tiny = text.find("e-") != std::string::npos || text.find("E-") != std::string::npos;
      diags_.error("RV0103", span,
                   "float literal `" + text + "` " +
                       (tiny ? "underflows (smaller than the smallest normal double)"
                             : "overflows to infinity"))
          .help(tiny ? "use 0.0, or a scale that is representable" : "use a large finite bound");
      return make(span, ErrorExpr{});
    }
    return make(span, std::move(n));
  }

  /// primary : BAD_NUMBER   (error production)
  ExprPtr bad_number(RP::BadNumberContext* ctx, SourceSpan span) {
    std::string text = ctx->BAD_NUMBER()->getText();
    Diagnostic& d = diags_.error("RV0102", span, "malformed number `" + text + "`");
    std::size_t letters = text.find_first_of("abcdfghijklmnopqrstuvwxyzABCDFGHIJKLMNOPQRSTUVWXYZ_");
    if (text.size() > 1 && (text[1] == 'x' || text[1] == 'X')) {
      d.note("numbers are decimal; there are no hexadecimal literals");
    } else if (std::count(text.begin(), text.end(), '.') > 1) {
      d.note("a number has at most one decimal point");
    } else if (letters != std::string::npos) {
      std::string digits = text.substr(0, letters);
      d.help("to multiply, write `" + digits + " * " + text.substr(letters) + "`");
    } else {
      d.note("an exponent needs digits, as in `1e-5`");
    }
    return make(span, ErrorExpr{});
  }

  /// primary : dotted (LPAREN argList? RPAREN)?     dotted : IDENT (DOT IDENT)* ;
  ExprPtr name_or_call(RP::NameOrCallContext* ctx, SourceSpan span) {
    auto* dotted = rule_at<RP::DottedContext>(ctx, 0);
    std::string text = dotted_text(dotted);
    if (ctx->children.size() > 1) {  // ( argList? )
      Call call{text, ctx_span(dotted), {}, {}};
      if (ctx->children.size() == 4) arguments(rule_at<RP::ArgListContext>(ctx, 2), call);
      return make(span, std::move(call));
    }
    if (dotted->children.size() == 1) return make(span, Name{text});
    std::string last = token_at(dotted, dotted->children.size() - 1)->getText();
    std::string first = token_at(dotted, 0)->getText();
    Diagnostic& d = diags_.error("RV0109", span, "`" + text + "`: there is no attribute access");
    if (const rv::LibraryName* lib = is_library_module(first) ? find_library_name(text) : nullptr) {
      d.help(std::string(lib->how.empty() ? "write `" + std::string(lib->builtin) + "`" : std::string(lib->how)));
    } else if (first == "self" || first == "env") {
      d.note("a reward sees this step's variables only; it keeps no state between steps")
          .help("if the task declares `" + last + "`, add it to the program's inputs and write `" + last + "`");
    } else {
      d.help("declare `" + last + "` as an input of the program and write `" + last + "`");
    }
    return make(span, ErrorExpr{});
  }

  /// argList : argument (COMMA argument)* COMMA? ;
  /// argument : (keyword=IDENT ASSIGN)? expr ;
  void arguments(RP::ArgListContext* ctx, Call& call) {
    for (RP::ArgumentContext* a : ctx->argument()) {
      if (a->keyword && a->keyword->getText() == "axis") {
        SourceSpan at = SourceSpan::cover(token_span(a->keyword), token_span(a->ASSIGN()->getSymbol()));
        call.keywords.push_back(Keyword{"axis", at, expr(a->expr())});
        continue;
      }
      if (a->keyword && keyword_argument(a)) continue;  // dropped: the call is checked without it
      if (!call.keywords.empty()) {
        diags_.error("RV0112", ctx_span(a), "a positional argument after `axis=`")
            .help("write `axis=` last");
      }
      call.args.push_back(expr(a->expr()));
    }
  }

  // A vector literal's elements: no keywords here.
  std::vector<ExprPtr> args(RP::ArgListContext* ctx) {
    std::vector<ExprPtr> out;
    for (RP::ArgumentContext* a : ctx->argument()) {
      if (a->keyword && keyword_argument(a)) continue;
      out.push_back(expr(a->expr()));
    }
    return out;
  }

  // `f(x, dim=-1)`: built-ins take their arguments by position, but for the
  // reductions' `axis=` (kept, and checked against the argument's shape).
  // True when the argument has no place here (`dim=`, `keepdim=`) and is dropped.
  bool keyword_argument(RP::ArgumentContext* a) {
    std::string k = a->keyword->getText();
    SourceSpan at = SourceSpan::cover(token_span(a->keyword), token_span(a->ASSIGN()->getSymbol()));
    Diagnostic& d = diags_.error("RV0112", at, "`" + k + "=`: the only keyword argument is the reductions' `axis=`");
    if (k == "dim") {
      d.help("a program sees one environment, so a reduction of a vector runs over the whole vector: leave "
             "`dim=` out; for a matrix `float[N, M]`, write `axis=0` (down the columns) or `axis=1` (along "
             "each row)");
      return true;
    } else if (k == "keepdim" || k == "keepdims") {
      d.help("reductions give a scalar for a vector and a vector for a matrix with `axis=`: leave `" + k + "` out");
      return true;
    } else if (k == "min" || k == "max" || k == "a_min" || k == "a_max" || k == "lo" || k == "hi") {
      d.help("pass the bounds by position: `clip(x, lo, hi)`");
    } else {
      d.help("pass the value by position, in the order `revolvec builtins` lists");
    }
    return false;
  }

  // dotted : IDENT (DOT IDENT)* ; the tokens' text run together.
  static std::string dotted_text(RP::DottedContext* ctx) {
    std::string text;
    for (std::size_t i = 0; i < ctx->children.size(); ++i) text += token_at(ctx, i)->getText();
    return text;
  }
};

}  // namespace

syntax::Program build_syntax_tree(rvgen::RewardParser::ProgramContext* tree,
                                  antlr4::CommonTokenStream& tokens, Diagnostics& diags) {
  AstBuilder builder(tokens, diags);
  return builder.program(tree);
}

}  // namespace rv
