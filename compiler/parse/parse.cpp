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
      if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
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

  static void add_help(Diagnostic& d, antlr4::Parser* parser, const antlr4::Token* found,
                       const std::vector<std::size_t>& expected) {
    std::size_t type = found->getType();
    std::string text = found->getText();
    if (contains(expected, RP::REWARD) && (text == "def" || text == "import" || text == "from")) {
      d.help("a program is `reward NAME for ENV(input: type, ...) { ... }`, not a Python function");
    } else if (contains(expected, RP::REWARD)) {
      d.help("a program starts with `reward NAME for ENV(input: type, ...) {`");
    } else if (type == RP::COLON && contains(expected, RP::LBRACE)) {
      d.help("blocks are written with braces: `if cond { ... } else { ... }`");
    } else if (type == RP::LBRACKET && contains(expected, RP::ASSIGN)) {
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
    (void)parser;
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
  ParserErrors parse_errors(diags);
  NestingGuard guard;
  RP::ProgramContext* tree = nullptr;
  try {
    tree = run_parser(parser, tokens, parse_errors, guard);
  } catch (const NestingTooDeep& e) {
    report_nesting(diags, e.span);
    return std::nullopt;
  }
  if (parse_errors.count > 0 || parser.getNumberOfSyntaxErrors() > 0) return std::nullopt;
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
