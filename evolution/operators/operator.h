// The genetic operators of the loop behind one interface: initialisation,
// mutation of one parent, crossover of two. The LLM operator (llm_operator.h)
// and the offline operator (offline_operator.h) implement it; the loop does
// not know which one it drives.
//
// An operator returns a Proposal: a program that passed the front end and
// that the run does not have yet (it claims the program's key in the
// request's ProgramIndex), or no program and the reason (the diagnostics of
// the last attempt). It never returns a program that fails to check or
// repeats one: the loop trains what it gets.
//
// Reflection is Eureka's step: a whole new program written from the best
// one and what its training showed (the LLM operator); operators without a
// model of their own treat it as a mutation of the best.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "evolution/operators/program_index.h"

namespace rv::evo {

enum class OperationKind { Init, Mutation, Crossover, Reflection };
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
  ProgramIndex* known = nullptr;    // the run's programs (nullptr: no check)
};

struct Proposal {
  bool ok = false;
  std::string program;      // canonical text when ok
  std::string op;           // e.g. "mutation:swap-transform", "llm:crossover"
  std::string note;         // what was done, one sentence
  std::string key;          // the program's key when ok
  std::string diagnostics;  // JSON diagnostics or an error when !ok
  int llm_calls = 0;
  int64_t llm_tokens = 0;
  double llm_cost = 0;
  std::optional<bool> compiled_first_try;
  int repair_rounds = 0;
  int duplicates = 0;             // replies that repeated a program of the run
  bool budget_exhausted = false;  // an LLM cap (calls, tokens, cost) was reached
  bool endpoint_failed = false;   // the LLM endpoint fails for good: stop the run
};

class Operator {
 public:
  virtual ~Operator() = default;
  virtual std::string name() const = 0;
  virtual Proposal propose(const OperatorRequest& request) = 0;
  // How many proposals may run at once (propose is then called from that
  // many threads).
  virtual int concurrency() const { return 1; }
  // The loop's stop flag (Ctrl-C): an operator that waits on something
  // slow gives up when it turns true.
  virtual void set_interrupt(const std::atomic<bool>* /*flag*/) {}
};

}  // namespace rv::evo
