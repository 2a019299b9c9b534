// Who may use the feedback server: evaluators invited with a token
// (`revolvec feedback invite RUN --count N`) and one admin token for the
// operator's page. Tokens are 128 random bits in hex, stored in the run
// database (table `evaluators`), so invitations survive a restart of the
// server and every judgement can be traced to the link it came through.
//
// ensure_judging_tables adds the server's tables (evaluators, assignments)
// to a run database when they are missing; runs made before the server
// existed gain them on first use.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "evolution/store/run_db.h"

namespace rv::evo {

struct Evaluator {
  int64_t id = 0;
  std::string name;   // "evaluator-3", "admin"
  std::string role;   // "judge" or "admin"
  std::string token;
};

void ensure_judging_tables(RunDb& db);

// `count` new judges, named evaluator-<id>.
std::vector<Evaluator> invite_evaluators(RunDb& db, int count);
// The admin (created on first call).
Evaluator admin_evaluator(RunDb& db);
std::optional<Evaluator> evaluator_by_token(RunDb& db, const std::string& token);
std::vector<Evaluator> evaluators(RunDb& db);  // in id order

// 32 hex digits from the system's random device.
std::string new_token();

}  // namespace rv::evo
