#include "evolution/operators/make_operator.h"

#include "evolution/llm/chat_client.h"
#include "evolution/llm/llm_operator.h"
#include "evolution/operators/offline_operator.h"

namespace rv::evo {

const char* operation_name(OperationKind k) {
  switch (k) {
    case OperationKind::Init: return "init";
    case OperationKind::Mutation: return "mutation";
    case OperationKind::Crossover: return "crossover";
    case OperationKind::Reflection: return "reflection";
  }
  return "?";
}

std::unique_ptr<Operator> make_operator(const RunConfig& c, RunDb& db) {
  if (c.op == OperatorKind::Llm) return std::make_unique<LlmOperator>(c, db, api_key_from_env(c.llm));
  return std::make_unique<OfflineOperator>(c.run.task, c.offline);
}

}  // namespace rv::evo
