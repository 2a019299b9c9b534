// The docs stay true: a document embeds a section generated from the code's
// own tables (the built-ins, the diagnostic codes, the configuration keys)
// between `<!-- NAME:begin -->` and `<!-- NAME:end -->`, and a test compares
// it with what the code generates now. REVOLVEC_UPDATE_GOLDEN=1 rewrites the
// section instead.
#pragma once

#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace rv::test {

inline void check_doc_section(const std::filesystem::path& doc, const std::string& name, const std::string& expected) {
  std::ifstream in(doc, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  std::string begin = "<!-- " + name + ":begin -->\n", end = "<!-- " + name + ":end -->";
  std::size_t b = text.find(begin), e = text.find(end);
  REQUIRE_MESSAGE(b != std::string::npos, doc.string() << " lacks " << begin);
  REQUIRE(e != std::string::npos);
  b += begin.size();
  std::string actual = text.substr(b, e - b);
  if (std::getenv("REVOLVEC_UPDATE_GOLDEN") && actual != expected) {
    text.replace(b, e - b, expected);
    std::ofstream(doc, std::ios::binary) << text;
    return;
  }
  CHECK_MESSAGE(actual == expected, "section " << name << " of " << doc.string() << " is stale; expected:\n"
                                               << expected);
}

}  // namespace rv::test
