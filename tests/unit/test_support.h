// Helpers shared by the tests: paths into the source tree, file listing,
// and running the front end on a string.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "compiler/frontend.h"

namespace rv::test {

std::filesystem::path source_dir();
std::filesystem::path golden_dir();
std::vector<std::filesystem::path> files_with_extension(const std::filesystem::path& dir,
                                                        const std::string& ext);
std::string read_file(const std::filesystem::path& p);

// Every .rv program that must check without errors: examples/ and tests/golden/pass/.
std::vector<std::filesystem::path> valid_programs();

// Runs the front end on `text` against the shipped schemas.
FrontendResult check(const std::string& text, const FrontendOptions& options = {});

// The codes of all diagnostics, in source order.
std::vector<std::string> codes(const FrontendResult& r);

}  // namespace rv::test
