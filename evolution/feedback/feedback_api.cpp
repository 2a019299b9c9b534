#include "evolution/feedback/feedback_api.h"

#include <fmt/format.h>

#include <filesystem>
#include <regex>

#include "envs/registry.h"
#include "evolution/feedback/bradley_terry.h"
#include "evolution/feedback/human_feedback.h"
#include "evolution/feedback/pair_schedule.h"
#include "evolution/run/run_dir.h"

namespace rv::evo {

namespace {

using nlohmann::json;

std::vector<std::string> string_list(const json& side, const char* name, const char* key) {
  if (!side.contains(key)) return {};
  const json& v = side[key];
  if (!v.is_array()) throw JudgingError(400, fmt::format("`{}.{}` must be a list of aspect names", name, key));
  std::vector<std::string> out;
  for (const json& a : v) {
    if (!a.is_string()) throw JudgingError(400, fmt::format("`{}.{}` must be a list of aspect names", name, key));
    out.push_back(a.get<std::string>());
  }
  return out;
}

json side_of(const json& body, const char* name) {
  if (!body.contains(name)) return json::object();
  if (!body[name].is_object()) throw JudgingError(400, fmt::format("`{}` must be an object", name));
  return body[name];
}

Judgement parse_judgement(const std::string& text) {
  json body = json::parse(text, nullptr, false);
  if (body.is_discarded() || !body.is_object()) throw JudgingError(400, "the body is not a JSON object");
  if (!body.contains("assignment") || !body["assignment"].is_number_integer()) {
    throw JudgingError(400, "`assignment` must be the integer id of the pair");
  }
  if (!body.contains("submission") || !body["submission"].is_string()) {
    throw JudgingError(400, "`submission` must be a string (the form's id)");
  }
  std::string outcome = body.value("outcome", json()).is_string() ? body["outcome"].get<std::string>() : "";
  Judgement j;
  j.assignment = body["assignment"].get<int64_t>();
  j.submission = body["submission"].get<std::string>();
  if (outcome == "left") j.outcome = Outcome::LeftWins;
  else if (outcome == "right") j.outcome = Outcome::RightWins;
  else if (outcome == "tie") j.outcome = Outcome::Tie;
  else throw JudgingError(400, "`outcome` must be \"left\", \"right\" or \"tie\"");
  json left = side_of(body, "left"), right = side_of(body, "right");
  j.left_satisfactory = string_list(left, "left", "satisfactory");
  j.left_needs_work = string_list(left, "left", "needs_improvement");
  j.right_satisfactory = string_list(right, "right", "satisfactory");
  j.right_needs_work = string_list(right, "right", "needs_improvement");
  return j;
}

}  // namespace

ApiReply api_error(int status, const std::string& message) { return {status, {{"error", message}}}; }

FeedbackApi::FeedbackApi(std::string run_dir)
    : run_dir_(std::move(run_dir)), db_(RunDb::open(RunDir(run_dir_).db_path())) {
  config_ = parse_config(db_.meta("config"), RunDir(run_dir_).db_path());
  try {
    aspects_ = envs::load_task(config_.run.task)->info().aspects;
  } catch (const envs::TaskError&) {  // the task folder moved: the page still shows the pairs
  }
  ensure_judging_tables(db_);
}

Evaluator FeedbackApi::admin() {
  std::lock_guard lock(mutex_);
  return admin_evaluator(db_);
}

std::optional<Evaluator> FeedbackApi::who(const std::string& token, const std::string& role) {
  std::optional<Evaluator> e = evaluator_by_token(db_, token);
  if (!e || (role == "admin" && e->role != "admin")) return std::nullopt;
  return e;
}

bool FeedbackApi::allowed(const std::string& token, const std::string& role) {
  std::lock_guard lock(mutex_);
  return who(token, role).has_value();
}

json FeedbackApi::side(int64_t id, const std::string& token) {
  json videos = json::array();
  std::error_code ec;
  std::string dir = RunDir(run_dir_).individual_dir(id);
  for (int k = 0; std::filesystem::exists(fmt::format("{}/video_{}.webm", dir, k), ec); ++k) {
    videos.push_back(fmt::format("/media/{}/video_{}.webm?token={}", id, k, token));
  }
  std::optional<Individual> i = db_.find(id);
  return {{"id", id}, {"generation", i ? i->generation : -1}, {"videos", videos}};
}

ApiReply FeedbackApi::pair(const std::string& token) {
  std::lock_guard lock(mutex_);
  std::optional<Evaluator> e = who(token, "judge");
  if (!e) return api_error(403, "a valid invitation token is needed");
  std::optional<Assignment> a = next_pair(db_, *e, config_.feedback.comparisons);
  std::optional<FeedbackRound> round = open_feedback_round(db_);
  if (!a) {
    std::string why = round ? "nothing left for you to judge in this round: thank you"
                            : "no feedback round is open: come back when the next generation is trained";
    return {200, {{"assignment", nullptr}, {"message", why}, {"round", round ? json(round->generation) : json()}}};
  }
  return {200, {{"assignment", a->id}, {"round", a->round}, {"left", side(a->left, token)},
                {"right", side(a->right, token)}, {"aspects", aspects_}, {"evaluator", e->name}}};
}

ApiReply FeedbackApi::judgement(const std::string& token, const std::string& body) {
  std::lock_guard lock(mutex_);
  std::optional<Evaluator> e = who(token, "judge");
  if (!e) return api_error(403, "a valid invitation token is needed");
  try {
    SubmitResult r = record_judgement(db_, *e, parse_judgement(body), aspects_);
    return {200, {{"stored", true}, {"duplicate", r == SubmitResult::Duplicate}}};
  } catch (const JudgingError& err) {
    return api_error(err.status(), err.what());
  } catch (const std::invalid_argument& err) {
    return api_error(400, err.what());
  }
}

std::optional<std::string> FeedbackApi::media(const std::string& token, const std::string& id,
                                              const std::string& file, int& status) {
  static const std::regex kId("[0-9]{1,18}"), kFile("video_[0-9]{1,4}\\.webm");
  std::lock_guard lock(mutex_);
  status = 404;
  if (!std::regex_match(id, kId) || !std::regex_match(file, kFile)) return std::nullopt;
  if (!who(token, "judge")) {
    status = 403;
    return std::nullopt;
  }
  std::string path = RunDir(run_dir_).individual_dir(std::stoll(id)) + "/" + file;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
  status = 200;
  return path;
}

}  // namespace rv::evo
