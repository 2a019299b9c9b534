// The LLM's prompts: the texts of prompts/ (compiled into the binary),
// filled in for an environment and a request. `{{name}}` placeholders are
// replaced; a placeholder without a value is an error, so a prompt edited
// with a typo fails the tests instead of reaching the model.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "evolution/llm/chat_client.h"
#include "evolution/operators/operator.h"
#include "evolution/run/config.h"

namespace rv::evo {

// Replaces every {{key}}; throws std::invalid_argument naming a key that
// has no value.
std::string render_template(const std::string& text, const std::map<std::string, std::string>& values);

// The raw text of prompts/NAME.md; throws for an unknown name.
std::string prompt_text(const std::string& name);

// The system message for an environment (task, variables from the schema,
// the built-in reference card, the rules, the output format). How policies
// are scored: people's judgements, or a fitness score; the fitness
// function's formula only with automatic feedback and
// `prompts.show_fitness_definition`.
std::string system_prompt(const std::string& env, FeedbackMode mode, const PromptsSection& prompts = {});
// The user message for an initialisation, mutation or crossover request,
// or (Reflection) the report on the best program's training that follows
// it in Eureka's conversation.
std::string operation_prompt(const OperatorRequest& request, FeedbackMode mode, const PromptsSection& prompts = {});
// The messages of a request: the system prompt, then the operation's prompt;
// for Reflection, the initialisation prompt, the best program as the
// model's own reply, and the report on its training.
std::vector<ChatMessage> conversation(const std::string& env, const OperatorRequest& request, FeedbackMode mode,
                                   const PromptsSection& prompts = {});
// The repair request after a rejected reply.
std::string repair_prompt(const std::string& problem);
// The environment's variables, one line each (names, types, units, meaning).
std::string variables_text(const std::string& env);

}  // namespace rv::evo
