// The report model as JSON, the one form the page's script reads (it is
// embedded in the HTML file). Field names follow the model's; a missing
// number is null, never NaN, so the script can tell "no value" apart.
#pragma once

#include <nlohmann/json.hpp>

#include "evolution/report/report_model.h"

namespace rv::evo {

nlohmann::json to_json(const RunReport& r);

}  // namespace rv::evo
