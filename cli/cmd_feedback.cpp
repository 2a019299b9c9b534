// `revolvec feedback serve|invite|status RUN`.
#include <fmt/format.h>
#include <pthread.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli/feedback_commands.h"
#include "evolution/feedback/evaluators.h"
#include "evolution/feedback/feedback_api.h"
#include "evolution/feedback/feedback_server.h"
#include "evolution/run/run_dir.h"

namespace rv::cli {

namespace {

using namespace rv::evo;

std::string base_url(const FeedbackArgs& a) {
  if (!a.url.empty()) return a.url.back() == '/' ? a.url.substr(0, a.url.size() - 1) : a.url;
  return fmt::format("http://{}:{}", a.bind == "0.0.0.0" ? "127.0.0.1" : a.bind, a.port);
}

// `evolve RUN &` followed at once by `feedback serve RUN` may look before
// the loop has made the database: give it a few seconds.
void wait_for_database(const std::string& run) {
  std::string path = RunDir(run).db_path();
  for (int i = 0; i < 100 && !std::filesystem::exists(path); ++i) {
    if (i == 0) fmt::print(stderr, "feedback: waiting for {} to appear\n", path);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

int serve(const FeedbackArgs& a) {
  wait_for_database(a.run);
  sigset_t signals;  // SIGINT/SIGTERM go to a waiting thread that stops the server cleanly
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  FeedbackServer server(a.run);
  int port = server.bind(a.bind, a.port);
  FeedbackArgs shown = a;
  shown.port = port;
  Evaluator admin = server.api().admin();
  fmt::print("feedback server for {} listening on http://{}:{}\n", a.run, a.bind, port);
  fmt::print("admin page: {}/admin?token={}\n", base_url(shown), admin.token);
  fmt::print("invite evaluators with: revolvec feedback invite {} --count N --url {}\n", a.run, base_url(shown));
  std::fflush(stdout);
  std::thread waiter([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    server.stop();
  });
  server.listen();
  pthread_kill(waiter.native_handle(), SIGTERM);  // when listen ended for another reason
  waiter.join();
  fmt::print("feedback server stopped\n");
  return 0;
}

int invite(const FeedbackArgs& a) {
  RunDb db = RunDb::open(RunDir(a.run).db_path());
  for (const Evaluator& e : invite_evaluators(db, a.count)) {
    fmt::print("{}  {}/judge?token={}\n", e.name, base_url(a), e.token);
  }
  return 0;
}

int status(const FeedbackArgs& a) {
  FeedbackApi api(a.run);
  ApiReply r = api.status(api.admin().token);
  if (a.json) {
    fmt::print("{}\n", r.body.dump(2));
    return 0;
  }
  const auto& round = r.body["open_round"];
  fmt::print("generation {}; {} judgements; rating by {}\n", r.body["generation"].get<int>(),
             r.body["comparisons"].get<size_t>(), r.body["rating"].get<std::string>());
  if (round.is_null()) fmt::print("no round open\n");
  else fmt::print("round {} open: {} individuals, {} awaiting judgement\n", round["generation"].get<int>(),
                  round["individuals"].size(), round["awaiting"].size());
  for (const auto& x : r.body["ratings"]) {
    fmt::print("  {:>5}  gen {}  {:>3} comparisons  Elo {:7.1f}  BT {:7.1f} [{:.0f}, {:.0f}]\n", x["id"].get<int64_t>(),
               x["generation"].get<int>(), x["comparisons"].get<int>(), x["elo"].get<double>(), x["bt"].get<double>(),
               x["bt_lower"].get<double>(), x["bt_upper"].get<double>());
  }
  return 0;
}

}  // namespace

int run_feedback(const FeedbackArgs& a) {
  try {
    if (a.action == "serve") return serve(a);
    if (a.action == "invite") return invite(a);
    if (a.action == "status") return status(a);
    std::cerr << "revolvec feedback: unknown action " << a.action << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "revolvec feedback " << a.action << ": " << e.what() << "\n";
    return 2;
  }
}

}  // namespace rv::cli
