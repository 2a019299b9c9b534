// The feedback server's admin gets a fresh report of its run at
// /admin/report (evolution/report/report_page.h, served_report_page): only
// with the admin's token, with the run's data and its videos addressed
// through the server's /media route.
#include <doctest/doctest.h>
#include <httplib.h>

#include <filesystem>
#include <thread>

#include "evolution/feedback/evaluators.h"
#include "evolution/feedback/feedback_api.h"
#include "evolution/feedback/feedback_server.h"
#include "evolution/report/report_page.h"
#include "evolution/run/run_dir.h"
#include "evolution/store/run_db.h"
#include "tests/evolution/support.h"

using namespace rv::evo;
using namespace rv::evo::test;

TEST_CASE("served report: the admin's link gives a fresh report, a judge's does not") {
  std::string dir = temp_dir("report_served");
  RunConfig c = fake_run_config("loop", 1, 2);
  c.run.islands = 1;
  REQUIRE(evolve(c, dir) == LoopEnd::Finished);
  write_file_atomic(RunDir(dir).individual_dir(1) + "/video_0.webm", "stand-in");
  std::string judge;
  {
    RunDb db = RunDb::open(RunDir(dir).db_path());
    judge = invite_evaluators(db, 1)[0].token;
  }
  FeedbackServer server(dir);
  int port = server.bind("127.0.0.1", 0);
  std::thread t([&] { server.listen(); });
  httplib::Client client("127.0.0.1", port);
  std::string admin = server.api().admin().token;
  auto page = client.Get("/admin/report?token=" + admin);
  REQUIRE(page);
  CHECK(page->status == 200);
  CHECK(page->body.find("id=\"report-data\"") != std::string::npos);
  CHECK(page->body.find("\"media_prefix\":\"/media/\"") != std::string::npos);
  CHECK(page->body.find("\"path\":\"1/video_0.webm\"") != std::string::npos);
  CHECK(client.Get("/admin/report?token=" + judge)->status == 403);
  CHECK(client.Get("/admin/report")->status == 403);
  auto admin_page = client.Get("/admin?token=" + admin);
  REQUIRE(admin_page);
  CHECK(admin_page->body.find("/admin/report") != std::string::npos);
  server.stop();
  t.join();
}
