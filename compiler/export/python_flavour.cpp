#include "compiler/export/python_flavour.h"

namespace rv {

std::optional<PythonFlavour> parse_python_flavour(std::string_view text) {
  if (text == "numpy") return PythonFlavour::Numpy;
  if (text == "torch") return PythonFlavour::Torch;
  if (text == "python") return PythonFlavour::Python;
  return std::nullopt;
}

const char* flavour_name(PythonFlavour flavour) {
  switch (flavour) {
    case PythonFlavour::Numpy: return "numpy";
    case PythonFlavour::Torch: return "torch";
    case PythonFlavour::Python: return "python";
  }
  return "";
}

}  // namespace rv
