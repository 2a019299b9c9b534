// The natural-language feedback a judged individual passes to the LLM
// operator: what the judges preferred and which of the environment's
// aspects they ticked as satisfactory or needing improvement on its side,
// counted over all its comparisons and written through the template
// prompts/feedback_human.md (so the wording can change without code).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "evolution/feedback/match.h"

namespace rv::evo {

struct AspectTally {
  int judged = 0, preferred = 0, tied = 0, not_preferred = 0;
  std::map<std::string, int> satisfactory, needs_improvement;  // aspect -> times ticked

  // Counts one comparison from this individual's side.
  void add(double score, const std::vector<std::string>& good, const std::vector<std::string>& bad);
};

// "People compared videos of this policy ... 4 times: preferred 3 times,
// tied once, not preferred 0 times. Satisfactory: lane keeping (3 of 4
// judgements), ... Needs improvement: ..." Aspects in decreasing count.
// An individual nobody judged gets a sentence saying so.
std::string human_feedback_text(const AspectTally& tally);

}  // namespace rv::evo
