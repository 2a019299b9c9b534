// The feedback server's requests as plain functions from (token, body) to
// (HTTP status, JSON), kept apart from cpp-httplib so each rule (who may
// call what, what a valid judgement is) is tested without sockets and the
// HTTP layer (feedback_server.h) only routes. One object per run; every
// call takes its mutex, because the run database connection is shared by
// the server's worker threads.
//
//   GET  /api/pair               the caller's next pair (judge)
//   POST /api/judgement          store a judgement (judge)
//   GET  /api/admin/status       round, comparisons, ratings (admin)
//   POST /api/admin/close        close the open round (admin)
//   GET  /media/<id>/video_<k>.webm   a rendered rollout (judge or admin)
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "evolution/feedback/evaluators.h"
#include "evolution/run/config.h"
#include "evolution/store/run_db.h"

namespace rv::evo {

struct ApiReply {
  int status = 200;
  nlohmann::json body;
};

class FeedbackApi {
 public:
  explicit FeedbackApi(std::string run_dir);

  ApiReply pair(const std::string& token);
  ApiReply judgement(const std::string& token, const std::string& body);
  ApiReply status(const std::string& token);
  ApiReply close_round(const std::string& token);
  // The file of a video, or nullopt (403 when `status` says so, else 404).
  std::optional<std::string> media(const std::string& token, const std::string& id, const std::string& file,
                                   int& status);
  // Whether `token` may load a page of `role` ("judge" pages accept the admin too).
  bool allowed(const std::string& token, const std::string& role);

  const std::string& run_dir() const { return run_dir_; }
  Evaluator admin();

 private:
  std::optional<Evaluator> who(const std::string& token, const std::string& role);
  nlohmann::json side(int64_t id, const std::string& token);
  nlohmann::json ratings_json(const std::vector<int64_t>& round_ids);

  std::string run_dir_;
  RunDb db_;
  RunConfig config_;
  std::vector<std::string> aspects_;
  std::mutex mutex_;
};

// An error reply {"error": message}.
ApiReply api_error(int status, const std::string& message);

}  // namespace rv::evo
