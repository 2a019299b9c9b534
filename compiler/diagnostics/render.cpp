#include "compiler/diagnostics/render.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "compiler/support/text.h"

namespace rv {

namespace {

struct Palette {
  const char* bold = "";
  const char* error = "";
  const char* warning = "";
  const char* note = "";
  const char* help = "";
  const char* gutter = "";
  const char* reset = "";
};

Palette palette(bool color) {
  if (!color) return {};
  return {"\x1b[1m", "\x1b[1;31m", "\x1b[1;33m", "\x1b[1;36m", "\x1b[1;32m", "\x1b[34m", "\x1b[0m"};
}

// Byte offset of the code point at 1-based `column` in `line` (clamped).
std::size_t byte_of_column(std::string_view line, uint32_t column) {
  uint32_t col = 1;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if ((static_cast<unsigned char>(line[i]) & 0xC0) == 0x80) continue;
    if (col == column) return i;
    ++col;
  }
  return line.size();
}

// Whitespace that lines the caret up under `prefix` (tabs stay tabs).
std::string caret_padding(std::string_view prefix) {
  std::string pad;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    unsigned char c = static_cast<unsigned char>(prefix[i]);
    if ((c & 0xC0) == 0x80) continue;
    pad += (c == '\t') ? '\t' : ' ';
  }
  return pad;
}

void render_snippet(std::string& out, const Diagnostic& d, const SourceFile& source,
                    const Palette& p) {
  std::string_view line = source.line(d.span.line);
  std::string number = std::to_string(d.span.line);
  std::string blank(number.size(), ' ');
  std::size_t begin = byte_of_column(line, d.span.column);
  std::size_t end = line.size();
  if (d.span.end_line == d.span.line && d.span.end_column > d.span.column) {
    end = byte_of_column(line, d.span.end_column);
  }
  std::size_t width = std::max<std::size_t>(1, utf8_length(line.substr(begin, end - begin)));
  const char* mark = d.severity == Severity::Error ? p.error : p.warning;
  out += fmt::format("{}{} |{} {}\n", p.gutter, number, p.reset, line);
  out += fmt::format("{}{} |{} {}{}{}{}\n", p.gutter, blank, p.reset,
                     caret_padding(line.substr(0, begin)), mark, std::string(width, '^'), p.reset);
}

}  // namespace

std::string render_text(const std::vector<Diagnostic>& diags, const SourceFile* source,
                        const std::string& default_file, const RenderOptions& options) {
  const Palette p = palette(options.color);
  std::string out;
  for (const Diagnostic& d : diags) {
    const std::string& file = d.file.empty() ? default_file : d.file;
    bool is_error = d.severity == Severity::Error;
    std::string where = d.span.valid() ? fmt::format("{}:{}:{}", file, d.span.line, d.span.column)
                                       : file;
    out += fmt::format("{}{}:{} {}{}[{}]{}: {}{}{}\n", p.bold, where, p.reset,
                       is_error ? p.error : p.warning, is_error ? "error" : "warning", d.code,
                       p.reset, p.bold, d.message, p.reset);
    if (source && d.span.valid() && d.span.line <= source->line_count()) {
      render_snippet(out, d, *source, p);
    }
    for (const std::string& n : d.notes) out += fmt::format("{}note:{} {}\n", p.note, p.reset, n);
    for (const std::string& h : d.helps) out += fmt::format("{}help:{} {}\n", p.help, p.reset, h);
  }
  return out;
}

std::string render_json(const std::vector<Diagnostic>& diags, const SourceFile* source,
                        const std::string& default_file) {
  nlohmann::json list = nlohmann::json::array();
  std::size_t errors = 0;
  for (const Diagnostic& d : diags) {
    if (d.severity == Severity::Error) ++errors;
    nlohmann::json j;
    j["severity"] = d.severity == Severity::Error ? "error" : "warning";
    j["code"] = d.code;
    j["message"] = d.message;
    j["file"] = d.file.empty() ? default_file : d.file;
    if (d.span.valid()) {
      j["line"] = d.span.line;
      j["column"] = d.span.column;
      j["end_line"] = d.span.end_line;
      j["end_column"] = d.span.end_column;
      if (source) j["source_line"] = std::string(source->line(d.span.line));
    }
    j["notes"] = d.notes;
    j["help"] = d.helps;
    if (d.replacement) j["replacement"] = *d.replacement;
    list.push_back(std::move(j));
  }
  nlohmann::json doc{{"file", default_file},
                     {"errors", errors},
                     {"warnings", diags.size() - errors},
                     {"diagnostics", std::move(list)}};
  return doc.dump();
}

}  // namespace rv
