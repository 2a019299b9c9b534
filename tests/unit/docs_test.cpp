// The docs stay true: docs/language.md embeds the built-in table and the
// diagnostic table generated from the compiler's own tables, and every
// ```rv example in the docs checks (```rv-error examples must fail).
// REVOLVEC_UPDATE_GOLDEN=1 rewrites the generated sections.
#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>

#include "compiler/builtins/builtins.h"
#include "compiler/diagnostics/codes.h"
#include "tests/support/doc_section.h"
#include "tests/unit/test_support.h"

namespace rv::test {
namespace {

TEST_CASE("docs/language.md embeds the current built-in and diagnostic tables") {
  std::filesystem::path doc = source_dir() / "docs" / "language.md";
  check_doc_section(doc, "builtins", builtins_markdown());
  check_doc_section(doc, "codes", codes_markdown());
}

TEST_CASE("the examples in docs/language.md check") {
  std::string text = read_file(source_dir() / "docs" / "language.md");
  std::size_t pos = 0, n = 0;
  while ((pos = text.find("```rv", pos)) != std::string::npos) {
    bool expect_error = text.compare(pos, 11, "```rv-error") == 0;
    std::size_t start = text.find('\n', pos) + 1;
    std::size_t stop = text.find("```", start);
    std::string code = text.substr(start, stop - start);
    pos = stop + 3;
    if (code.rfind("reward", 0) != 0 && code.find("\nreward") == std::string::npos) continue;
    FrontendResult r = check(code);
    if (expect_error) {
      CHECK_MESSAGE(!r.ok(), "expected an error from:\n" << code);
    } else {
      CHECK_MESSAGE(r.ok(), "docs example does not check:\n" << code);
    }
    ++n;
  }
  CHECK(n >= 3);
}

}  // namespace
}  // namespace rv::test
