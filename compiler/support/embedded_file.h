// A file compiled into the binary (schemas, prompts), so that `revolvec`
// runs from any directory without an install step. The tables are generated
// by cmake/RevolvecEmbed.cmake.
#pragma once

#include <span>
#include <string_view>

namespace rv {

struct EmbeddedFile {
  std::string_view name;  // key given at embed time, e.g. "driving"
  std::string_view text;  // the file's bytes
};

}  // namespace rv
