// Diagnostics as data. Every stage adds to one Diagnostics collection and
// nothing is printed until the end, so the command line, the JSON output the
// evolution loop feeds back to the LLM, and the golden tests all see the same
// list, sorted in source order.
#pragma once

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "compiler/source/source_file.h"

namespace rv {

enum class Severity { Error, Warning };

struct Diagnostic {
  Severity severity = Severity::Error;
  std::string code;     // "RV1005"; every code is listed in diagnostics/codes.cpp
  std::string message;  // one line, no trailing period
  std::string file;     // the program's file name ("" = the current file)
  SourceSpan span;      // !valid() for whole-file diagnostics
  std::vector<std::string> notes;  // facts that explain the error
  std::vector<std::string> helps;  // what to do about it
  std::optional<std::string> replacement;  // text that fixes the span, when known

  Diagnostic& note(std::string text);
  Diagnostic& help(std::string text);
  // A help line plus a machine-applicable replacement of the span.
  Diagnostic& suggest(std::string replacement_text, std::string help_text);
  Diagnostic& set_file(std::string name);
};

class Diagnostics {
 public:
  // Stop adding errors after this many; the driver checks `full()` between
  // statements so a huge broken file does not produce a million lines.
  static constexpr std::size_t kMaxErrors = 50;

  Diagnostic& error(std::string code, SourceSpan span, std::string message);
  Diagnostic& warning(std::string code, SourceSpan span, std::string message);

  bool has_errors() const { return errors_ > 0; }
  std::size_t error_count() const { return errors_; }
  std::size_t warning_count() const { return list_.size() - errors_; }
  bool full() const { return errors_ >= kMaxErrors; }
  bool empty() const { return list_.empty(); }

  // All diagnostics, whole-file ones first, then by position (stable).
  std::vector<Diagnostic> sorted() const;
  const std::deque<Diagnostic>& unsorted() const { return list_; }
  void append(const Diagnostics& other);

 private:
  Diagnostic& add(Severity severity, std::string code, SourceSpan span, std::string message);
  std::deque<Diagnostic> list_;  // deque: references returned by error() stay valid
  std::size_t errors_ = 0;
};

}  // namespace rv
