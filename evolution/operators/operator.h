// The genetic operators of the loop behind one interface: initialisation,
// mutation of one parent, crossover of two. The LLM operator (llm_operator.h)
// and the offline operator (offline_operator.h) implement it; the loop does
// not know which one it drives.
//
// An operator returns a Proposal: a program that passed the front end, or
// no program and the reason (the diagnostics of the last attempt). It never
// returns a program that fails to check: the loop trains what it gets.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rv::evo {

enum class OperationKind { Init, Mutation, Crossover };
const char* operation_name(OperationKind k);

// What the operator may know about a parent.
struct ParentInfo {
  int64_t id = 0;
  std::string program;          // source text
  double fitness = 0;
  std::string feedback;         // natural-language feedback ("" when none)
  std::string component_stats;  // ComponentStats JSON from its training ("" when none)
};

struct OperatorRequest {
  OperationKind kind = OperationKind::Init;
  int generation = 0, slot = 0, attempt = 0;
  std::vector<ParentInfo> parents;  // 0, 1 or 2
  uint64_t seed = 0;                // this proposal's own random stream
};

struct Proposal {
  bool ok = false;
  std::string program;      // canonical text when ok
  std::string op;           // e.g. "mutation:swap-transform", "llm:crossover"
  std::string note;         // what was done, one sentence
  std::string diagnostics;  // JSON diagnostics or an error when !ok
  int llm_calls = 0;
  int64_t llm_tokens = 0;
  std::optional<bool> compiled_first_try;
  int repair_rounds = 0;
  bool budget_exhausted = false;  // the LLM call or token cap was reached
};

class Operator {
 public:
  virtual ~Operator() = default;
  virtual std::string name() const = 0;
  virtual Proposal propose(const OperatorRequest& request) = 0;
};

}  // namespace rv::evo
