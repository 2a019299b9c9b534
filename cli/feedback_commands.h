// `revolvec feedback serve|invite|status RUN`: the human-feedback server
// and its invitations (cmd_feedback.cpp; evolution/feedback/ does the work).
#pragma once

#include <string>

namespace rv::cli {

struct FeedbackArgs {
  std::string action;               // serve | invite | status
  std::string run;                  // the run directory
  std::string bind = "127.0.0.1";   // serve
  int port = 8080;                  // serve (0: any free port)
  int count = 1;                    // invite: how many evaluators
  std::string url;                  // invite: the server's address as evaluators reach it
  bool json = false;                // status --json
};
int run_feedback(const FeedbackArgs& args);

}  // namespace rv::cli
