// `revolvec report` (cmd_report.cpp), declared apart from commands.h and
// evolve_commands.h so the report issue adds its command without touching
// the others'.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rv::cli {

struct ReportArgs {
  std::vector<std::string> runs;       // RUN (several with --compare)
  std::optional<std::string> output;   // -o FILE.html (default RUN/report.html; --compare: compare.html)
  bool copy_media = false;             // --copy-media: videos beside the report, in FILE_media/
  bool compare = false;                // --compare: the runs side by side
};
int run_report(const ReportArgs& args);

}  // namespace rv::cli
