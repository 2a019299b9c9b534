// Small text utilities the front end needs in several places: UTF-8
// validation (the lexer must never see invalid bytes), edit distance for
// "did you mean" suggestions, and joining names into readable lists.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rv {

// Offset of the first byte that is not part of valid UTF-8 (overlong forms,
// surrogates and code points above U+10FFFF count as invalid), or nullopt.
std::optional<std::size_t> find_invalid_utf8(std::string_view text);

// Number of code points in a valid UTF-8 string.
std::size_t utf8_length(std::string_view text);

// Optimal string alignment distance (Levenshtein plus adjacent transposition).
std::size_t edit_distance(std::string_view a, std::string_view b);

// Up to `limit` candidates close to `name`, best first: case-insensitive
// equality, then small edit distance, then (when `containment`) one name
// containing the other. Containment suits variables (`torso_height` for
// `height`); for functions it suggests names that compute something else
// (`norm` for `normalize`), so function lookups turn it off.
std::vector<std::string> nearest_names(std::string_view name,
                                       const std::vector<std::string>& candidates,
                                       std::size_t limit = 3, bool containment = true);

// "`a`, `b` or `c`" (with `conjunction` as the last separator).
std::string quoted_list(const std::vector<std::string>& items,
                        std::string_view conjunction = "or");

// Shortest text that strtod reads back as exactly `value` ("0.5", "1e-05"
// becomes "1e-05"), always with a '.' or an exponent so it reads as a float.
std::string format_double(double value);

}  // namespace rv
