#include "compiler/parse/parse.h"

#include <fmt/format.h>

#include <mutex>

#include "RewardLexer.h"
#include "RewardParser.h"
#include "antlr4-runtime.h"
#include "compiler/parse/build_ast.h"
#include "compiler/support/text.h"

namespace rv {

namespace {

using RP = rvgen::RewardParser;

struct NestingTooDeep {
  SourceSpan span;
};

SourceSpan at(std::size_t line, std::size_t column0, std::size_t width = 1) {
  auto l = static_cast<uint32_t>(line);
  auto c = static_cast<uint32_t>(column0) + 1;
  return SourceSpan{l, c, l, c + static_cast<uint32_t>(std::max<std::size_t>(width, 1))};
}

// ------------------------------------------------------------------ lexer errors

class LexerErrors : public antlr4::BaseErrorListener {
 public:
  LexerErrors(const SourceFile& source, Diagnostics& diags) : source_(source), diags_(diags) {}
  std::size_t count = 0;

  void syntaxError(antlr4::Recognizer*, antlr4::Token*, size_t line, size_t column,
                   const std::string&, std::exception_ptr) override {
    if (++count > 20) return;
    std::string ch = character_at(line, column);
    Diagnostic& d = diags_.error("RV0100", at(line, column), "unexpected character " + describe(ch));
    if (ch == "\"" || ch == "'") {
      d.note("there are no strings in reward programs (and this one is not closed on its line)");
    } else if (ch == "?") {
      d.help("conditional expressions are written `if c then a else b`");
    } else if (ch == "@") {
      d.help("for a dot product write `dot(a, b)`");
    } else if (ch == "\xe2\x80\x9c" || ch == "\xe2\x80\x9d" || ch == "\xe2\x80\x98" ||
               ch == "\xe2\x80\x99" || ch == "\xe2\x88\x92") {
      d.help("this typographic character is not ASCII; retype it");
    }
  }

 private:
  const SourceFile& source_;
  Diagnostics& diags_;

  std::string character_at(std::size_t line, std::size_t column0) const {
    std::string_view text = source_.line(static_cast<uint32_t>(line));
    std::size_t col = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if ((static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) continue;
      if (col++ == column0) {
        std::size_t len = 1;
        while (i + len < text.size() && (static_cast<unsigned char>(text[i + len]) & 0xC0) == 0x80)
          ++len;
        return std::string(text.substr(i, len));
      }
    }
    return "";
  }

  static std::string describe(const std::string& ch) {
    if (ch.empty()) return "(end of line)";
    unsigned char c = static_cast<unsigned char>(ch[0]);
    if (ch.size() == 1 && (c < 0x20 || c == 0x7F)) return fmt::format("U+{:04X}", c);
    if (ch.size() == 1) return "`" + ch + "`";
    // Decode the code point for the message.
    uint32_t cp = c & (ch.size() == 2 ? 0x1F : ch.size() == 3 ? 0x0F : 0x07);
    for (std::size_t i = 1; i < ch.size(); ++i) cp = (cp << 6) | (static_cast<unsigned char>(ch[i]) & 0x3F);
    return fmt::format("`{}` (U+{:04X})", ch, cp);
  }
};

// ------------------------------------------------------------------ parser errors

bool starts_expression(std::size_t type) {
  switch (type) {
    case RP::IF: case RP::NOT: case RP::C_NOT: case RP::MINUS: case RP::PLUS: case RP::INT:
    case RP::NUMBER: case RP::BAD_NUMBER: case RP::TRUE: case RP::FALSE: case RP::IDENT:
    case RP::LPAREN: case RP::LBRACKET:
      return true;
    default:
      return false;
  }
}

std::string token_name(const antlr4::dfa::Vocabulary& vocab, std::size_t type) {
  switch (type) {
    case antlr4::Token::EOF: return "end of file";
    case RP::IDENT: return "a name";
    case RP::INT: case RP::NUMBER: return "a number";
    case RP::STRING: return "";  // an error production, never what a program should write
    default: break;
  }
  std::string lit = vocab.getLiteralName(type);
  if (lit.size() >= 2) return "`" + lit.substr(1, lit.size() - 2) + "`";
  return vocab.getDisplayName(type);
}

std::string describe_found(const antlr4::Token* t) {
  switch (t->getType()) {
    case antlr4::Token::EOF: return "end of file";
    case RP::IDENT: return "name `" + t->getText() + "`";
    case RP::INT: case RP::NUMBER: return "number `" + t->getText() + "`";
    default: return "`" + t->getText() + "`";
  }
}

class ParserErrors : public antlr4::BaseErrorListener {
 public:
  explicit ParserErrors(Diagnostics& diags) : diags_(diags) {}
  std::size_t count = 0;

  void syntaxError(antlr4::Recognizer* recognizer, antlr4::Token* found, size_t line,
                   size_t column, const std::string&, std::exception_ptr) override {
    ++count;
    if (line == last_line_ || count > 20) return;  // one error per line: the rest cascade
    last_line_ = line;
    auto* parser = static_cast<antlr4::Parser*>(recognizer);
    std::vector<std::size_t> expected;
    for (ssize_t t : parser->getExpectedTokens().toList()) expected.push_back(static_cast<std::size_t>(t));
    std::string width_text = found->getType() == antlr4::Token::EOF ? " " : found->getText();
    Diagnostic& d = diags_.error("RV0101", at(line, column, utf8_length(width_text)),
                                 "unexpected " + describe_found(found) +
                                     expected_text(parser->getVocabulary(), expected));
    add_help(d, parser, found, expected);
  }

 private:
  Diagnostics& diags_;
  std::size_t last_line_ = 0;

  static bool contains(const std::vector<std::size_t>& set, std::size_t type) {
    return std::find(set.begin(), set.end(), type) != set.end();
  }

  static std::string expected_text(const antlr4::dfa::Vocabulary& vocab,
                                   const std::vector<std::size_t>& expected) {
    std::vector<std::string> names;
    bool expression = false;
    for (std::size_t t : expected) {
      if (starts_expression(t) && contains(expected, RP::IDENT) && contains(expected, RP::LPAREN)) {
        expression = true;
        continue;
      }
      std::string n = token_name(vocab, t);
      if (!n.empty() && std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    }
    if (expression) names.insert(names.begin(), "an expression");
    if (names.empty() || names.size() > 6) return "";
    std::string out = "; expected ";
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
      out += names[i];
    }
    return out;
  }

  // `name[` at the start of a statement: a dictionary or list being filled.
  static bool after_statement_name(antlr4::Parser* parser, const antlr4::Token* found) {
    antlr4::TokenStream* tokens = parser->getTokenStream();
    for (ssize_t i = static_cast<ssize_t>(found->getTokenIndex()) - 1; i >= 0; --i) {
      antlr4::Token* t = tokens->get(static_cast<std::size_t>(i));
      if (t->getChannel() != antlr4::Token::DEFAULT_CHANNEL) continue;
      if (t->getType() != RP::IDENT) return false;
      for (ssize_t j = i - 1; j >= 0; --j) {
        antlr4::Token* before = tokens->get(static_cast<std::size_t>(j));
        if (before->getChannel() != antlr4::Token::DEFAULT_CHANNEL) continue;
        return before->getLine() < t->getLine() || before->getType() == RP::LBRACE;
      }
      return false;
    }
    return false;
  }

  static void add_help(Diagnostic& d, antlr4::Parser* parser, const antlr4::Token* found,
                       const std::vector<std::size_t>& expected) {
    std::size_t type = found->getType();
    std::string text = found->getText();
    bool at_start = parser->getContext() && parser->getContext()->getRuleIndex() == RP::RuleProgram &&
                    contains(expected, RP::REWARD) && !contains(expected, RP::RBRACE);
    if (at_start && (text == "def" || text == "import" || text == "from")) {
      d.help("a program is `reward NAME for ENV(input: type, ...) { ... }`, not a Python function");
    } else if (at_start) {
      d.help("a program starts with `reward NAME for ENV(input: type, ...) {`");
    } else if (type == RP::COLON && contains(expected, RP::LBRACE)) {
      d.help("blocks are written with braces: `if cond { ... } else { ... }`");
    } else if (type == RP::LBRACKET && (contains(expected, RP::ASSIGN) || after_statement_name(parser, found))) {
      d.help("there are no dictionaries; define each reward term with `component NAME = ...`");
    } else if (type == RP::FOR) {
      d.help("there are no loops; use vector built-ins such as sum, mean, norm and dot");
    } else if (contains(expected, RP::THEN)) {
      d.help("conditional expressions are written `if c then a else b`");
    } else if (type == RP::IDENT && (text == "while" || text == "def" || text == "lambda")) {
      d.help("reward programs have no loops or functions");
    } else if (type == RP::IDENT && contains(expected, RP::RBRACE)) {
      d.help("statements start with `let`, `component`, `total` or `if`");
    }
  }
};

// ------------------------------------------------------------------ recovery

// Panic-mode recovery at statement boundaries: after a syntax error, skip to
// the next token that starts a statement (or closes a block) instead of
// ANTLR's default of deleting or inserting single tokens inside loops, which
// resynchronises in the middle of an expression and reports cascades.
class StatementRecovery : public antlr4::DefaultErrorStrategy {
 public:
  void sync(antlr4::Parser*) override {}

  void recover(antlr4::Parser* parser, std::exception_ptr) override {
    antlr4::TokenStream* tokens = parser->getTokenStream();
    std::size_t index = tokens->index();
    if (index == last_index_ && tokens->LA(1) != antlr4::Token::EOF) {
      parser->consume();  // no progress since the last error: skip one token
    }
    last_index_ = tokens->index();
    beginErrorCondition(parser);
    while (!is_sync_point(tokens->LA(1))) parser->consume();
  }

 private:
  std::size_t last_index_ = static_cast<std::size_t>(-1);

  static bool is_sync_point(std::size_t type) {
    switch (type) {
      case RP::LET: case RP::COMPONENT: case RP::TOTAL: case RP::IF: case RP::RBRACE:
      case RP::RETURN: case antlr4::Token::EOF:
        return true;
      default:
        return false;
    }
  }
};

// ------------------------------------------------------------------ nesting guard

// Counts the recursive rules on the parser's stack; throws past kMaxNesting.
class NestingGuard : public antlr4::tree::ParseTreeListener {
 public:
  void enterEveryRule(antlr4::ParserRuleContext* ctx) override {
    if (!counts(ctx)) return;
    if (++depth_ > kMaxNesting) {
      const antlr4::Token* t = ctx->getStart();
      throw NestingTooDeep{at(t->getLine(), t->getCharPositionInLine(),
                              utf8_length(t->getText()))};
    }
  }
  void exitEveryRule(antlr4::ParserRuleContext* ctx) override {
    if (counts(ctx)) --depth_;
  }
  void visitTerminal(antlr4::tree::TerminalNode*) override {}
  void visitErrorNode(antlr4::tree::ErrorNode*) override {}
  void reset() { depth_ = 0; }

 private:
  int depth_ = 0;
  // Brackets, call arguments, conditional arms and blocks nest through
  // `expr` and `block`; prefix operators through `unary` and `notExpr`, which
  // count only when they start with their operator.
  static bool counts(antlr4::ParserRuleContext* ctx) {
    std::size_t first = ctx->getStart() ? ctx->getStart()->getType() : 0;
    switch (ctx->getRuleIndex()) {
      case RP::RuleExpr: case RP::RuleBlock:
        return true;
      case RP::RuleUnary:
        return first == RP::MINUS || first == RP::PLUS;
      case RP::RuleNotExpr:
        return first == RP::NOT || first == RP::C_NOT;
      default:
        return false;
    }
  }
};

void report_nesting(Diagnostics& diags, SourceSpan span) {
  diags.error("RV0104", span, fmt::format("nesting is too deep (more than {} levels)", kMaxNesting))
      .help("name intermediate values with `let` to flatten the expression");
}

// Parses with SLL prediction first (fast, enough for almost every input) and
// falls back to full LL with error recovery and reporting when SLL fails.
RP::ProgramContext* run_parser(RP& parser, antlr4::CommonTokenStream& tokens,
                               ParserErrors& errors, NestingGuard& guard) {
  parser.removeErrorListeners();
  parser.addParseListener(&guard);
  parser.getInterpreter<antlr4::atn::ParserATNSimulator>()->setPredictionMode(
      antlr4::atn::PredictionMode::SLL);
  parser.setErrorHandler(std::make_shared<antlr4::BailErrorStrategy>());
  try {
    return parser.program();
  } catch (const antlr4::ParseCancellationException&) {
  }
  tokens.seek(0);
  parser.reset();
  guard.reset();
  parser.addErrorListener(&errors);
  parser.getInterpreter<antlr4::atn::ParserATNSimulator>()->setPredictionMode(
      antlr4::atn::PredictionMode::LL);
  parser.setErrorHandler(std::make_shared<StatementRecovery>());
  return parser.program();
}

// ------------------------------------------------------------------ statement-by-statement recovery

// When the whole program does not parse, it is parsed again one statement
// at a time, so that one mistake does not hide the others: each statement
// (a chunk of tokens, split where a new line starts a statement) is parsed
// inside a copy of the program's header, its first error reported, and the
// statements that parse are kept for the checker. Names that a broken
// statement would define are remembered, so their uses do not cascade into
// "unknown name" errors.
struct Chunk {
  std::size_t begin, end;  // indices into the token stream, [begin, end)
};

bool ends_expression(std::size_t type) {
  switch (type) {
    case RP::IDENT: case RP::INT: case RP::NUMBER: case RP::BAD_NUMBER: case RP::RPAREN: case RP::RBRACKET:
    case RP::RBRACE: case RP::TRUE: case RP::FALSE: case RP::COLON: case RP::STRING:
      return true;
    default:
      return false;
  }
}

bool starts_statement(std::size_t type, std::size_t prev, std::size_t next) {
  switch (type) {
    case RP::IF: case RP::ELIF:
      return true;
    case RP::ELSE:
      return prev != RP::RBRACE;
    case RP::IDENT: case RP::TOTAL: case RP::REWARD:
      return next == RP::ASSIGN || next == RP::PLUS_ASSIGN || next == RP::MINUS_ASSIGN ||
             next == RP::STAR_ASSIGN || next == RP::SLASH_ASSIGN;
    default:
      return false;
  }
}

// The default-channel tokens' indices.
std::vector<std::size_t> visible(antlr4::CommonTokenStream& tokens) {
  std::vector<std::size_t> out;
  for (antlr4::Token* t : tokens.getTokens()) {
    if (t->getChannel() == antlr4::Token::DEFAULT_CHANNEL) out.push_back(t->getTokenIndex());
  }
  return out;
}

// `if`, `elif` or `else` starting a line that ends with `:`.
bool python_block(antlr4::CommonTokenStream& tokens, const std::vector<std::size_t>& v, std::size_t k, std::size_t to) {
  std::size_t type = tokens.get(v[k])->getType();
  if (type != RP::IF && type != RP::ELIF && type != RP::ELSE) return false;
  std::size_t line = tokens.get(v[k])->getLine(), last = k;
  while (last + 1 < to && tokens.get(v[last + 1])->getLine() == line) ++last;
  return tokens.get(v[last])->getType() == RP::COLON;
}

// Splits the visible tokens `v[from, to)` into statements.
std::vector<Chunk> split_statements(antlr4::CommonTokenStream& tokens, const std::vector<std::size_t>& v,
                                    std::size_t from, std::size_t to) {
  std::vector<Chunk> out;
  int depth = 0;
  std::size_t start = from;
  for (std::size_t k = from; k < to; ++k) {
    antlr4::Token* t = tokens.get(v[k]);
    std::size_t type = t->getType();
    // These never occur inside an expression: an unclosed bracket before
    // them is a mistake of the statement before.
    bool keyword = type == RP::LET || type == RP::COMPONENT || type == RP::RETURN || python_block(tokens, v, k, to);
    if (k > start && (depth == 0 || keyword)) {
      antlr4::Token* prev = tokens.get(v[k - 1]);
      std::size_t next = k + 1 < to ? tokens.get(v[k + 1])->getType() : antlr4::Token::EOF;
      if (t->getLine() > prev->getLine() &&
          (keyword || (ends_expression(prev->getType()) && starts_statement(type, prev->getType(), next)))) {
        out.push_back({v[start], v[k]});
        start = k;
        depth = 0;
      }
    }
    if (type == RP::LPAREN || type == RP::LBRACKET || type == RP::LBRACE) ++depth;
    if ((type == RP::RPAREN || type == RP::RBRACKET || type == RP::RBRACE) && depth > 0) --depth;
  }
  if (start < to) out.push_back({v[start], to < v.size() ? v[to] : tokens.size() - 1});
  return out;
}

// The name a statement defines (`let x`, `component x`, `x = `), if any.
std::string defined_name(antlr4::CommonTokenStream& tokens, const Chunk& c) {
  std::vector<antlr4::Token*> t;
  for (std::size_t i = c.begin; i < c.end && t.size() < 2; ++i) {
    if (tokens.get(i)->getChannel() == antlr4::Token::DEFAULT_CHANNEL) t.push_back(tokens.get(i));
  }
  if (t.size() == 2 && (t[0]->getType() == RP::LET || t[0]->getType() == RP::COMPONENT) &&
      t[1]->getType() == RP::IDENT) {
    return t[1]->getText();
  }
  if (!t.empty() && t[0]->getType() == RP::IDENT) return t[0]->getText();
  return "";
}

class ChunkParser {
 public:
  ChunkParser(antlr4::CommonTokenStream& tokens, std::size_t header_end, Diagnostics& diags)
      : tokens_(tokens), header_end_(header_end), diags_(diags) {}

  // Parses header + tokens [begin, end) + `}`; the program, or nullopt with
  // the first syntax error reported.
  std::optional<syntax::Program> parse(std::size_t begin, std::size_t end) { return parse_tokens(begin, end, {}); }

  // `let NAME = tokens [begin, end)`, to check an expression on its own.
  std::optional<syntax::Program> parse_condition(std::size_t begin, std::size_t end, const std::string& name) {
    antlr4::Token* at = tokens_.get(begin);
    std::vector<std::unique_ptr<antlr4::Token>> let;
    let.push_back(synthetic(RP::LET, "let", at));
    let.push_back(synthetic(RP::IDENT, name, at));
    let.push_back(synthetic(RP::ASSIGN, "=", at));
    return parse_tokens(begin, end, std::move(let));
  }

 private:
  std::optional<syntax::Program> parse_tokens(std::size_t begin, std::size_t end,
                                              std::vector<std::unique_ptr<antlr4::Token>> prefix) {
    std::vector<std::unique_ptr<antlr4::Token>> list;
    for (std::size_t i = 0; i <= header_end_; ++i) list.push_back(copy(tokens_.get(i)));
    for (auto& t : prefix) list.push_back(std::move(t));
    for (std::size_t i = begin; i < end; ++i) list.push_back(copy(tokens_.get(i)));
    antlr4::Token* last = tokens_.get(end > 0 ? end - 1 : 0);
    list.push_back(synthetic(RP::RBRACE, "}", last));
    end_line_ = list.back()->getLine(), end_column_ = list.back()->getCharPositionInLine();
    list.push_back(synthetic(antlr4::Token::EOF, "<EOF>", last));
    antlr4::ListTokenSource source(std::move(list));
    antlr4::CommonTokenStream stream(&source);
    stream.fill();
    RP parser(&stream);
    Diagnostics local;
    ParserErrors errors(local);
    NestingGuard guard;
    RP::ProgramContext* tree = run_parser(parser, stream, errors, guard);
    if (errors.count > 0 || parser.getNumberOfSyntaxErrors() > 0) {
      first_error(local);
      return std::nullopt;
    }
    syntax::Program p = build_syntax_tree(tree, stream, local);
    diags_.append(local);
    return p;
  }

  antlr4::CommonTokenStream& tokens_;
  std::size_t header_end_;
  std::size_t end_line_ = 0, end_column_ = 0;  // where the synthetic `}` of the chunk being parsed is
  Diagnostics& diags_;

  static std::unique_ptr<antlr4::Token> copy(antlr4::Token* t) { return std::make_unique<antlr4::CommonToken>(t); }
  static std::unique_ptr<antlr4::Token> synthetic(std::size_t type, const std::string& text, antlr4::Token* at) {
    auto t = std::make_unique<antlr4::CommonToken>(at);  // keeps `at`'s source: error recovery reads it
    t->setType(type);
    t->setText(text);
    t->setChannel(antlr4::Token::DEFAULT_CHANNEL);
    t->setLine(at->getLine());
    t->setCharPositionInLine(at->getCharPositionInLine() + at->getText().size());
    return t;
  }
  // The chunk's first error; "expected `}`" refers to the synthetic end of
  // the chunk, not to anything the writer should add, so it is left out.
  void first_error(const Diagnostics& local) {
    for (const Diagnostic& d : local.unsorted()) {
      if (d.severity != Severity::Error) continue;
      Diagnostics one;
      Diagnostic& copy = one.error(d.code, d.span, d.message) = d;
      const std::string end = "unexpected `}`";
      if (d.span.line == end_line_ && d.span.column == end_column_ + 1 && copy.message.rfind(end, 0) == 0) {
        copy.message = "the statement ends early" + copy.message.substr(end.size());
      }
      const std::string tail = "; expected `}`";
      if (copy.message.size() > tail.size() && copy.message.compare(copy.message.size() - tail.size(), tail.size(), tail) == 0) {
        copy.message.resize(copy.message.size() - tail.size());
      }
      diags_.append(one);
      return;
    }
  }
};

// `if c:`, `elif c:` or `else:` on a line of its own: a Python block. Reported
// as such, and the condition checked as the expression it is (as a `let` of a
// name no program can use), so a mistake inside it is found too.
bool python_block_header(antlr4::CommonTokenStream& tokens, const Chunk& c, Diagnostics& diags, ChunkParser& chunks,
                         syntax::Program& program) {
  std::vector<antlr4::Token*> t;
  for (std::size_t i = c.begin; i < c.end; ++i) {
    if (tokens.get(i)->getChannel() == antlr4::Token::DEFAULT_CHANNEL) t.push_back(tokens.get(i));
  }
  if (t.size() < 2 || t.back()->getType() != RP::COLON) return false;
  std::size_t first = t[0]->getType();
  if (first != RP::IF && first != RP::ELIF && first != RP::ELSE) return false;
  antlr4::Token* colon = t.back();
  diags.error("RV0101", at(colon->getLine(), colon->getCharPositionInLine()), "a Python block: `" +
                                                                                   t[0]->getText() + " ...:`")
      .help("blocks are written with braces: `if cond { ... } elif cond { ... } else { ... }`, and a value "
            "that depends on a condition is often clearer as `if c then a else b`");
  if (first == RP::ELSE || t.size() < 3) return true;
  std::optional<syntax::Program> cond =
      chunks.parse_condition(t[0]->getTokenIndex() + 1, colon->getTokenIndex(), "condition'" + std::to_string(t[0]->getLine()));
  if (cond) {
    for (syntax::Stmt& s : cond->body.statements) program.body.statements.push_back(std::move(s));
  }
  return true;
}

// The index of the header's `{` (the first at bracket depth 0), or nullopt.
std::optional<std::size_t> header_brace(antlr4::CommonTokenStream& tokens, const std::vector<std::size_t>& v) {
  int depth = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    std::size_t type = tokens.get(v[k])->getType();
    if (type == RP::LPAREN) ++depth;
    if (type == RP::RPAREN) --depth;
    if (type == RP::LBRACE && depth == 0) return k;
    if (type == RP::LET || type == RP::COMPONENT || type == RP::TOTAL) return std::nullopt;
  }
  return std::nullopt;
}

// Re-parses a program that failed as a whole (see above). Returns a partial
// program when its header parsed, else nullopt; either way every statement's
// first error is in `diags`.
std::optional<syntax::Program> parse_by_statements(antlr4::CommonTokenStream& tokens, Diagnostics& diags) {
  std::vector<std::size_t> v = visible(tokens);  // the last is EOF
  std::optional<std::size_t> brace = header_brace(tokens, v);
  if (!brace) return std::nullopt;
  ChunkParser chunks(tokens, v[*brace], diags);
  std::optional<syntax::Program> program = chunks.parse(v[*brace] + 1, v[*brace] + 1);
  if (!program) return std::nullopt;
  std::size_t body_end = v.size() - 1;  // EOF
  bool closed = body_end > *brace + 1 && tokens.get(v[body_end - 1])->getType() == RP::RBRACE;
  if (closed) --body_end;
  program->partial = true;
  for (const Chunk& c : split_statements(tokens, v, *brace + 1, body_end)) {
    if (diags.full()) break;
    if (python_block_header(tokens, c, diags, chunks, *program)) continue;
    std::optional<syntax::Program> one = chunks.parse(c.begin, c.end);
    if (!one) {
      if (std::string n = defined_name(tokens, c); !n.empty()) program->unparsed_names.push_back(n);
      continue;
    }
    for (syntax::Stmt& s : one->body.statements) program->body.statements.push_back(std::move(s));
  }
  if (!closed) {
    antlr4::Token* last = tokens.get(v[body_end > 0 ? body_end - 1 : 0]);
    diags.error("RV0101", at(last->getLine(), last->getCharPositionInLine() + last->getText().size()),
                "the program's closing `}` is missing");
  }
  return program;
}

bool only_comments(antlr4::CommonTokenStream& tokens) {
  for (antlr4::Token* t : tokens.getTokens()) {
    if (t->getChannel() == antlr4::Token::DEFAULT_CHANNEL && t->getType() != antlr4::Token::EOF)
      return false;
  }
  return true;
}

// The generated lexer and parser share their DFA caches between instances,
// and ANTLR's C++ runtime (4.9) does not promise that filling them from
// several threads at once is safe; the LLM proposals of a generation check
// their replies at once, so parses take turns (a parse takes under a
// millisecond once the caches are warm; a request to a model, seconds).
std::mutex& parser_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

std::optional<syntax::Program> parse_program(const SourceFile& source, Diagnostics& diags) {
  std::lock_guard lock(parser_mutex());
  if (find_invalid_utf8(source.text())) {  // load_source checks this; text from elsewhere may not be
    diags.error("RV0003", {}, "text is not valid UTF-8");
    return std::nullopt;
  }
  antlr4::ANTLRInputStream input(source.text());
  input.name = source.name();
  rvgen::RewardLexer lexer(&input);
  LexerErrors lex_errors(source, diags);
  lexer.removeErrorListeners();
  lexer.addErrorListener(&lex_errors);
  antlr4::CommonTokenStream tokens(&lexer);
  tokens.fill();
  if (lex_errors.count > 0) return std::nullopt;
  if (only_comments(tokens)) {
    diags.error("RV0004", {}, "the file holds no program")
        .help("a program starts with `reward NAME for ENV(input: type, ...) {`");
    return std::nullopt;
  }
  RP parser(&tokens);
  Diagnostics first_attempt;  // replaced by the statement-by-statement report when that finds the errors
  ParserErrors parse_errors(first_attempt);
  NestingGuard guard;
  RP::ProgramContext* tree = nullptr;
  try {
    tree = run_parser(parser, tokens, parse_errors, guard);
  } catch (const NestingTooDeep& e) {
    report_nesting(diags, e.span);
    return std::nullopt;
  }
  if (parse_errors.count > 0 || parser.getNumberOfSyntaxErrors() > 0) {
    Diagnostics again;
    try {
      std::optional<syntax::Program> partial = parse_by_statements(tokens, again);
      if (again.has_errors()) {  // else the recovery saw no error: keep the whole parse's report
        diags.append(again);
        return partial;
      }
    } catch (const NestingTooDeep&) {
    } catch (const TreeTooDeep&) {
    }
    diags.append(first_attempt);
    return std::nullopt;
  }
  try {
    return build_syntax_tree(tree, tokens, diags);
  } catch (const TreeTooDeep& e) {
    report_nesting(diags, e.span);
    return std::nullopt;
  }
}

std::string dump_tokens(const SourceFile& source) {
  std::lock_guard lock(parser_mutex());
  if (find_invalid_utf8(source.text())) return "";
  antlr4::ANTLRInputStream input(source.text());
  rvgen::RewardLexer lexer(&input);
  lexer.removeErrorListeners();
  antlr4::CommonTokenStream tokens(&lexer);
  tokens.fill();
  std::string out;
  const antlr4::dfa::Vocabulary& vocab = lexer.getVocabulary();
  for (antlr4::Token* t : tokens.getTokens()) {
    out += fmt::format("{}:{} {} {}\n", t->getLine(), t->getCharPositionInLine() + 1,
                       vocab.getSymbolicName(t->getType()), t->getText());
  }
  return out;
}

}  // namespace rv
