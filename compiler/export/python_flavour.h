// The three kinds of Python an exported reward can be written in. numpy and
// torch code is batch-shaped (one array element per environment); plain
// Python code takes one environment's floats and lists and uses `math`.
#pragma once

#include <optional>
#include <string_view>

namespace rv {

enum class PythonFlavour { Numpy, Torch, Python };

// "numpy", "torch" or "python"; nullopt for anything else.
std::optional<PythonFlavour> parse_python_flavour(std::string_view text);
const char* flavour_name(PythonFlavour flavour);

inline bool is_batch(PythonFlavour flavour) { return flavour != PythonFlavour::Python; }

}  // namespace rv
