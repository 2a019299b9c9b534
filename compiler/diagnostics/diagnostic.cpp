#include "compiler/diagnostics/diagnostic.h"

#include <algorithm>

namespace rv {

Diagnostic& Diagnostic::note(std::string text) {
  notes.push_back(std::move(text));
  return *this;
}

Diagnostic& Diagnostic::help(std::string text) {
  helps.push_back(std::move(text));
  return *this;
}

Diagnostic& Diagnostic::suggest(std::string replacement_text, std::string help_text) {
  replacement = std::move(replacement_text);
  helps.push_back(std::move(help_text));
  return *this;
}

Diagnostic& Diagnostic::set_file(std::string name) {
  file = std::move(name);
  return *this;
}

Diagnostic& Diagnostics::error(std::string code, SourceSpan span, std::string message) {
  ++errors_;
  return add(Severity::Error, std::move(code), span, std::move(message));
}

Diagnostic& Diagnostics::warning(std::string code, SourceSpan span, std::string message) {
  return add(Severity::Warning, std::move(code), span, std::move(message));
}

Diagnostic& Diagnostics::add(Severity severity, std::string code, SourceSpan span,
                             std::string message) {
  Diagnostic& d = list_.emplace_back();
  d.severity = severity;
  d.code = std::move(code);
  d.message = std::move(message);
  d.span = span;
  return d;
}

std::vector<Diagnostic> Diagnostics::sorted() const {
  std::vector<Diagnostic> out(list_.begin(), list_.end());
  std::stable_sort(out.begin(), out.end(), [](const Diagnostic& a, const Diagnostic& b) {
    if (a.span.valid() != b.span.valid()) return !a.span.valid();
    return span_before(a.span, b.span);
  });
  return out;
}

void Diagnostics::append(const Diagnostics& other) {
  for (const Diagnostic& d : other.list_) {
    list_.push_back(d);
    if (d.severity == Severity::Error) ++errors_;
  }
}

}  // namespace rv
