#include "evolution/feedback/feedback_server.h"

#include <fmt/format.h>
#include <httplib.h>

#include <fstream>
#include <map>
#include <span>
#include <sstream>
#include <stdexcept>

#include "compiler/support/embedded_file.h"
#include "evolution/feedback/feedback_api.h"
#include "evolution/report/report_page.h"

namespace rv::evo {

std::span<const EmbeddedFile> embedded_web();  // generated from evolution/feedback/web/

namespace {

constexpr std::size_t kMaxBody = 64 * 1024;
constexpr std::size_t kWorkers = 32;

std::string token_of(const httplib::Request& req) {
  std::string auth = req.get_header_value("Authorization");
  if (auth.rfind("Bearer ", 0) == 0) return auth.substr(7);
  return req.get_param_value("token");
}

std::string content_type(const std::string& name) {
  if (name.ends_with(".html")) return "text/html; charset=utf-8";
  if (name.ends_with(".css")) return "text/css; charset=utf-8";
  if (name.ends_with(".js")) return "text/javascript; charset=utf-8";
  return "application/octet-stream";
}

void reply(httplib::Response& res, const ApiReply& r) {
  res.status = r.status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(r.body.dump(), "application/json");
}

void page(httplib::Response& res, const std::string& name) {
  res.set_header("Cache-Control", "no-store");
  res.set_content(std::string(*web_asset(name)), content_type(name));
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

const std::string_view* web_asset(const std::string& name) {
  for (const EmbeddedFile& f : embedded_web()) {
    if (f.name == name) return &f.text;
  }
  return nullptr;
}

struct FeedbackServer::Impl {
  explicit Impl(const std::string& dir) : run_dir(dir), api(dir) { routes(); }
  void routes();
  void pages();
  std::string run_dir;
  FeedbackApi api;
  httplib::Server server;
};

void FeedbackServer::Impl::pages() {
  server.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("revolvec feedback server: open the invitation link you were given (/judge?token=...).\n",
                    "text/plain; charset=utf-8");
  });
  for (auto [path, role, file] : {std::tuple{"/judge", "judge", "judge.html"}, {"/admin", "admin", "admin.html"}}) {
    server.Get(path, [this, role, file](const httplib::Request& req, httplib::Response& res) {
      if (!api.allowed(token_of(req), role)) {
        res.status = 403;
        res.set_content("403: this page needs a valid invitation link (ask the operator for one).\n", "text/plain");
        return;
      }
      page(res, file);
    });
  }
  // A fresh `revolvec report` of the run, for the admin (docs/report.md).
  server.Get("/admin/report", [this](const httplib::Request& req, httplib::Response& res) {
    if (!api.allowed(token_of(req), "admin")) {
      res.status = 403;
      res.set_content("403: the report needs the admin's link.\n", "text/plain");
      return;
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(served_report_page(run_dir, token_of(req)), "text/html; charset=utf-8");
  });
  server.Get(R"(/static/([a-z_]+\.(css|js)))", [](const httplib::Request& req, httplib::Response& res) {
    std::string name = req.matches[1];
    if (!web_asset(name)) {
      res.status = 404;
      return;
    }
    page(res, name);
  });
}

void FeedbackServer::Impl::routes() {
  server.set_payload_max_length(kMaxBody);
  // SO_REUSEADDR only: cpp-httplib's default also sets SO_REUSEPORT, which
  // would let a second server bind a port that is in use and share it.
  server.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  // Browsers keep several connections per page open (videos, API), each
  // holding a worker while it is kept alive.
  server.new_task_queue = [] { return new httplib::ThreadPool(kWorkers); };
  pages();
  server.Get("/api/pair", [this](const httplib::Request& req, httplib::Response& res) {
    reply(res, api.pair(token_of(req)));
  });
  server.Post("/api/judgement", [this](const httplib::Request& req, httplib::Response& res) {
    reply(res, api.judgement(token_of(req), req.body));
  });
  server.Get("/api/admin/status", [this](const httplib::Request& req, httplib::Response& res) {
    reply(res, api.status(token_of(req)));
  });
  server.Post("/api/admin/close", [this](const httplib::Request& req, httplib::Response& res) {
    reply(res, api.close_round(token_of(req)));
  });
  server.Get(R"(/media/([^/]+)/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
    int status = 404;
    std::optional<std::string> path = api.media(token_of(req), req.matches[1], req.matches[2], status);
    if (!path) {
      res.status = status;
      return;
    }
    res.set_content(read_file(*path), "video/webm");  // status left to cpp-httplib: 206 for a Range request
  });
  server.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "internal error";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    reply(res, api_error(500, what));
  });
  server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty()) {
      res.set_content(fmt::format("{{\"error\": \"HTTP {}\"}}", res.status), "application/json");
    }
  });
}

FeedbackServer::FeedbackServer(const std::string& run_dir) : impl_(std::make_unique<Impl>(run_dir)) {}
FeedbackServer::~FeedbackServer() { stop(); }

int FeedbackServer::bind(const std::string& host, int port) {
  int bound = port == 0 ? impl_->server.bind_to_any_port(host) : (impl_->server.bind_to_port(host, port) ? port : -1);
  if (bound <= 0) throw std::runtime_error(fmt::format("cannot listen on {}:{} (in use, or not an address of this machine)", host, port));
  return bound;
}

void FeedbackServer::listen() { impl_->server.listen_after_bind(); }
void FeedbackServer::stop() { impl_->server.stop(); }
FeedbackApi& FeedbackServer::api() { return impl_->api; }

}  // namespace rv::evo
