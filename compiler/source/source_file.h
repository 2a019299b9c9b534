// A program's text as the front end sees it, and positions inside it.
//
// Loading is where hostile input is stopped first: missing files,
// directories, files over the size limit, invalid UTF-8 and NUL bytes all
// become diagnostics here, so the lexer only ever sees valid UTF-8 text.
// Positions are 1-based lines and 1-based columns counted in code points
// (what editors show and what the ANTLR lexer reports).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rv {

class Diagnostics;

struct SourceSpan {
  uint32_t line = 0;      // 1-based; 0 means "no position" (whole file)
  uint32_t column = 0;    // 1-based, in code points
  uint32_t end_line = 0;  // line of the last character
  uint32_t end_column = 0;  // one past the last character

  bool valid() const { return line != 0; }
  // The span from the start of `a` to the end of `b`.
  static SourceSpan cover(const SourceSpan& a, const SourceSpan& b);
  friend bool operator==(const SourceSpan&, const SourceSpan&) = default;
};

bool span_before(const SourceSpan& a, const SourceSpan& b);

class SourceFile {
 public:
  SourceFile(std::string name, std::string text);

  const std::string& name() const { return name_; }
  const std::string& text() const { return text_; }
  std::size_t line_count() const { return line_starts_.size(); }
  // The text of a 1-based line without its line terminator ("" when out of range).
  std::string_view line(uint32_t number) const;

 private:
  std::string name_;
  std::string text_;
  std::vector<std::size_t> line_starts_;
};

struct SourceLimits {
  std::size_t max_bytes = 1 << 20;  // 1 MiB
};

// Reads and validates a program file. On failure, adds a diagnostic
// (RV0001 unreadable, RV0002 too large, RV0003 not UTF-8 text) and returns
// nullopt. `io_error` is set when the failure was an I/O or usage problem
// (exit code 2) rather than a problem with the program's content.
std::optional<SourceFile> load_source(const std::string& path, Diagnostics& diags,
                                      bool* io_error = nullptr,
                                      const SourceLimits& limits = {});

// Validates text that did not come from a file (stdin, tests, the LLM).
std::optional<SourceFile> make_source(std::string name, std::string text, Diagnostics& diags,
                                      const SourceLimits& limits = {});

}  // namespace rv
