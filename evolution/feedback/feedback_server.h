// The feedback server (`revolvec feedback serve RUN`): cpp-httplib routes
// in front of FeedbackApi, plus the evaluation and admin pages (plain
// HTML/CSS/JS from evolution/feedback/web/, compiled into the binary, so
// nothing is loaded from anywhere else). Bodies above 64 KiB get 413; a
// token travels as `Authorization: Bearer TOKEN` or `?token=TOKEN`.
//
//   GET /judge?token=T      the evaluation page      GET /admin?token=T   the admin page
//   GET /static/<file>      its CSS and JS           the API: feedback_api.h
#pragma once

#include <memory>
#include <string>

namespace rv::evo {

class FeedbackApi;

class FeedbackServer {
 public:
  explicit FeedbackServer(const std::string& run_dir);
  ~FeedbackServer();
  FeedbackServer(const FeedbackServer&) = delete;
  FeedbackServer& operator=(const FeedbackServer&) = delete;

  // Binds `host`:`port` (0: any free port); returns the port. Throws when
  // the address cannot be bound.
  int bind(const std::string& host, int port);
  // Serves until stop() (from another thread or a signal handler's helper).
  void listen();
  void stop();

  FeedbackApi& api();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The embedded page or asset called `name` ("judge.html", "style.css", ...),
// or nullptr.
const std::string_view* web_asset(const std::string& name);

}  // namespace rv::evo
