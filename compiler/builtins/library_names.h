// What the functions of numpy, torch and Python's math module are called
// here, or why there is nothing to call. LLM drafts are written in those
// libraries' vocabulary; a near-spelling of a built-in is a dangerous
// suggestion for them (`normalize` is not `norm`), so the checker consults
// this table before it ever suggests a spelling, and suggests a built-in
// only when it computes the same thing.
#pragma once

#include <string>
#include <string_view>

namespace rv {

struct LibraryName {
  std::string_view name;     // the function's own name, without its module (`clamp`, `linalg.norm` -> `norm`)
  std::string_view builtin;  // the built-in computing the same, or "" when there is none
  std::string_view how;      // how to write it here (always set when `builtin` is empty)
};

// The entry for a callee as written (`np.clip`, `torch.nn.functional.normalize`,
// `math.pi`, `clamp`), or null when the table does not know it.
const LibraryName* find_library_name(std::string_view callee);

// True for the module prefixes of those libraries (`np`, `numpy`, `torch`,
// `math`, `F`, `jnp`, ...): the first part of such a dotted name.
bool is_library_module(std::string_view first_part);

}  // namespace rv
