// Python names for a program's inputs and locals. Program names are kept
// where Python allows them; a name that is a Python keyword, a name the
// generated code itself uses (np, math, float, ...) or one starting with
// '_' (reserved for the generated helpers and temporaries) gets a '_'
// appended or a 'v' prepended, and the checker's branch copies `x#1` and
// temporaries `%tmp3` become `x_1` and `tmp3`. Every name is unique.
#pragma once

#include <set>
#include <string>

namespace rv::pyexport {

class NameTable {
 public:
  // A unique Python identifier for the program name `name`.
  std::string add(const std::string& name);

 private:
  std::set<std::string> taken_;
};

}  // namespace rv::pyexport
