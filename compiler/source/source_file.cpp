#include "compiler/source/source_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compiler/diagnostics/diagnostic.h"
#include "compiler/support/text.h"

namespace rv {

SourceSpan SourceSpan::cover(const SourceSpan& a, const SourceSpan& b) {
  if (!a.valid()) return b;
  if (!b.valid()) return a;
  return SourceSpan{a.line, a.column, b.end_line, b.end_column};
}

bool span_before(const SourceSpan& a, const SourceSpan& b) {
  if (a.line != b.line) return a.line < b.line;
  return a.column < b.column;
}

SourceFile::SourceFile(std::string name, std::string text)
    : name_(std::move(name)), text_(std::move(text)) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text_.size(); ++i) {
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
  }
}

std::string_view SourceFile::line(uint32_t number) const {
  if (number == 0 || number > line_starts_.size()) return {};
  std::size_t begin = line_starts_[number - 1];
  std::size_t end = number < line_starts_.size() ? line_starts_[number] - 1 : text_.size();
  std::string_view out(text_.data() + begin, end - begin);
  if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
  return out;
}

namespace {

// Line and column (1-based, code points) of a byte offset in valid-prefix text.
SourceSpan position_of(std::string_view text, std::size_t offset) {
  uint32_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      ++column;
    }
  }
  return SourceSpan{line, column, line, column + 1};
}

}  // namespace

std::optional<SourceFile> make_source(std::string name, std::string text, Diagnostics& diags,
                                      const SourceLimits& limits) {
  if (text.size() > limits.max_bytes) {
    diags.error("RV0002", {}, "file is larger than the limit of " +
                                  std::to_string(limits.max_bytes) + " bytes")
        .set_file(name)
        .note("reward programs are short; a file this large is not a reward program");
    return std::nullopt;
  }
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  if (auto bad = find_invalid_utf8(text)) {
    SourceSpan at = position_of(text, *bad);
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text[*bad]));
    diags.error("RV0003", at, std::string("file is not UTF-8 text: invalid byte ") + hex)
        .set_file(name)
        .note("reward programs are plain UTF-8 text");
    return std::nullopt;
  }
  if (auto nul = text.find('\0'); nul != std::string::npos) {
    diags.error("RV0003", position_of(text, nul), "file contains a NUL byte (binary data?)")
        .set_file(name)
        .note("reward programs are plain UTF-8 text");
    return std::nullopt;
  }
  return SourceFile(std::move(name), std::move(text));
}

std::optional<SourceFile> load_source(const std::string& path, Diagnostics& diags,
                                      bool* io_error, const SourceLimits& limits) {
  namespace fs = std::filesystem;
  auto fail = [&](const std::string& message) {
    diags.error("RV0001", {}, message).set_file(path);
    if (io_error) *io_error = true;
    return std::nullopt;
  };
  std::error_code ec;
  fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return fail("cannot read file: no such file");
  if (fs::is_directory(st)) return fail("cannot read file: it is a directory");
  if (fs::is_regular_file(st)) {
    std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > limits.max_bytes) {
      diags.error("RV0002", {}, "file has " + std::to_string(size) +
                                    " bytes, more than the limit of " +
                                    std::to_string(limits.max_bytes))
          .set_file(path)
          .note("reward programs are short; a file this large is not a reward program");
      return std::nullopt;
    }
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(std::string("cannot read file: ") + std::strerror(errno));
  std::string text;
  char buf[64 * 1024];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > limits.max_bytes) break;  // do not read a huge file to the end
  }
  if (in.bad()) return fail("cannot read file: read error");
  return make_source(path, std::move(text), diags, limits);
}

}  // namespace rv
