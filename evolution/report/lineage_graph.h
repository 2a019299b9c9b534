// The lineage of a run as a picture: every individual a node (filled by
// fitness, grey when it never got one, outlined when it is on the best
// individual's line of descent), every parent link an edge (coloured by
// the child's operator). Graphviz lays it out (`dot -Tsvg`, Debian's
// graphviz): laying out a DAG well is a solved problem this project does not
// solve again. Each node links to `#individual-<id>` in the report.
#pragma once

#include <string>

#include "evolution/report/report_model.h"

namespace rv::evo {

// The graph in Graphviz's DOT language, one rank per generation.
std::string lineage_dot(const RunReport& r);

struct LineageSvg {
  std::string svg;    // the <svg> element ("" on failure)
  std::string error;  // why there is none (dot missing, dot failed)
};

// Runs `dot -Tsvg` on lineage_dot(r) (bounded by a timeout).
LineageSvg lineage_svg(const RunReport& r);

}  // namespace rv::evo
