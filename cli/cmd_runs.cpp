// `revolvec runs list|show|best|lineage|close-round` and
// `revolvec diff --run RUN A B`: reading runs (while they run, too: the
// database is opened read-mostly in WAL mode).
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli/evolve_commands.h"
#include "compiler/diff/program_diff.h"
#include "compiler/frontend.h"
#include "envs/schemas.h"
#include "evolution/feedback/human_feedback.h"
#include "evolution/run/config.h"
#include "evolution/run/run_dir.h"
#include "evolution/store/run_db.h"
#include "evolution/store/run_summary.h"

namespace rv::cli {

namespace {

namespace fs = std::filesystem;
using namespace rv::evo;
using nlohmann::json;

std::string fit(const std::optional<double>& f) { return f ? fmt::format("{:.4g}", *f) : "-"; }

std::optional<Individual> best_of(RunDb& db) { return run_best(db); }

std::string interval_text(const MeanInterval& m) {
  if (m.n == 0) return "no fresh seed trained";
  return fmt::format("{:.4g} [{:g}% {:.4g} to {:.4g}] over {} fresh seed{}", m.mean, kIntervalLevel * 100, m.lo, m.hi,
                     m.n, m.n == 1 ? "" : "s");
}

// `runs show`: the final re-evaluation beside the in-run fitness.
void print_final(const FinalEvaluation& f) {
  fmt::print("\nfinal re-evaluation on fresh seeds{} (the run's best is named by it):\n",
             f.complete ? "" : ", not complete yet");
  fmt::print("{:>4} {:>9} {:>9}  {}\n", "id", "in-run", "raw", "re-evaluated");
  for (const FinalScore& s : f.scores) {
    fmt::print("{:>4} {:>9} {:>9}  {}{}{}\n", s.individual, fit(s.in_run), fit(s.in_run_raw), interval_text(s.fresh),
               s.failed ? fmt::format(", {} failed", s.failed) : "", s.individual == f.best ? "  <- best" : "");
  }
}

CompileRates compile_rates(const std::vector<Individual>& all) {
  CompileRates r;
  for (const Individual& i : all) r.add(i);
  return r;
}

std::string tokens_text(const LlmUsage& u) {
  int64_t all = u.prompt_tokens + u.completion_tokens;
  if (u.estimated_tokens == 0) return fmt::format("{}", all);
  return fmt::format("{} ({} estimated)", all, u.estimated_tokens);
}

json usage_json(const LlmUsage& u) {
  return {{"calls", u.calls}, {"failed_calls", u.failed}, {"prompt_tokens", u.prompt_tokens},
          {"completion_tokens", u.completion_tokens}, {"estimated_tokens", u.estimated_tokens}, {"cost", u.cost}};
}

// LLM use per generation and for the run: calls, failed calls, tokens (with
// the share estimated from the text), cost; then the compile rates.
void print_llm(RunDb& db, const CompileRates& rates) {
  std::vector<LlmUsage> usage = db.llm_usage();
  if (usage.empty()) return;
  fmt::print("\nLLM calls (every HTTP attempt; cost from llm.price_per_million_*):\n");
  fmt::print("{:>10} {:>6} {:>7} {:>22} {:>12}\n", "generation", "calls", "failed", "tokens", "cost");
  for (const LlmUsage& u : usage) {
    fmt::print("{:>10} {:>6} {:>7} {:>22} {:>12.6f}\n", u.generation, u.calls, u.failed, tokens_text(u), u.cost);
  }
  LlmUsage t = total_usage(usage);
  fmt::print("{:>10} {:>6} {:>7} {:>22} {:>12.6f}\n", "run", t.calls, t.failed, tokens_text(t), t.cost);
  if (t.estimated_tokens > 0) {
    fmt::print("(estimated: the server sent no usage for some replies; four characters were counted as a token)\n");
  }
  if (rates.proposals > 0) {
    fmt::print("programs that checked: {} of {} on the first reply ({:.0f}%), {} after repair ({:.0f}%)\n",
               rates.first_try, rates.proposals, 100.0 * rates.first_try / rates.proposals, rates.after_repair,
               100.0 * rates.after_repair / rates.proposals);
  }
  if (rates.duplicates > 0) {
    fmt::print("{} {} repeated a program of the run and {} asked for again (never trained)\n", rates.duplicates,
               rates.duplicates == 1 ? "reply" : "replies", rates.duplicates == 1 ? "was" : "were");
  }
}

// `runs calls RUN`: every HTTP attempt, in order.
int calls(RunDb& db) {
  Statement s = db.db().prepare(
      "SELECT id, generation, slot, attempt, purpose, retry, http_status, finish_reason, prompt_tokens, "
      "completion_tokens, estimated, cost, latency_ms, error FROM llm_calls ORDER BY id");
  fmt::print("{:>5} {:>3} {:>4} {:>3} {:<12} {:>5} {:>6} {:<8} {:>8} {:>8} {:>10} {:>9}  error\n", "call", "gen",
             "slot", "try", "purpose", "retry", "status", "finish", "prompt", "reply", "cost", "ms");
  while (s.step()) {
    std::string mark = s.integer(10) ? "~" : "";
    fmt::print("{:>5} {:>3} {:>4} {:>3} {:<12} {:>5} {:>6} {:<8} {:>8} {:>8} {:>10.6f} {:>9.0f}  {}\n", s.integer(0),
               s.integer(1), s.integer(2), s.integer(3), s.text(4), s.integer(5), s.integer(6), s.text(7),
               mark + std::to_string(s.integer(8)), mark + std::to_string(s.integer(9)), s.real(11), s.real(12),
               s.text(13).substr(0, 120));
  }
  fmt::print("(~: estimated from the text; the server sent no usage)\n");
  return 0;
}

json individual_json(const Individual& i) {
  return {{"id", i.id}, {"generation", i.generation}, {"slot", i.slot}, {"attempt", i.attempt},
          {"island", i.island}, {"operator", i.op}, {"parents", i.parents}, {"status", status_name(i.status)},
          {"raw_fitness", i.raw_fitness ? json(*i.raw_fitness) : json()},
          {"fitness", i.fitness ? json(*i.fitness) : json()},
          {"selected", i.selected ? json(*i.selected) : json()}, {"note", i.operator_note}, {"error", i.error},
          {"llm_calls", i.llm_calls}, {"llm_tokens", i.llm_tokens}, {"llm_cost", i.llm_cost},
          {"duplicates", i.duplicates}, {"train_dir", i.train_dir}};
}

int show(RunDb& db, const std::string& run, bool as_json) {
  std::vector<Individual> all = db.all();
  CompileRates rates = compile_rates(all);
  if (as_json) {
    std::vector<LlmUsage> usage = db.llm_usage();
    json j{{"run", run}, {"individuals", json::array()}, {"llm_calls", db.llm_call_count()},
           {"llm_tokens", db.llm_token_count()}, {"llm", usage_json(total_usage(usage))},
           {"llm_per_generation", json::array()},
           {"compile_rates", {{"proposals", rates.proposals}, {"first_try", rates.first_try},
                              {"after_repair", rates.after_repair}, {"duplicates", rates.duplicates}}}};
    for (const LlmUsage& u : usage) {
      json row = usage_json(u);
      row["generation"] = u.generation;
      j["llm_per_generation"].push_back(row);
    }
    for (const Individual& i : all) {
      json row = individual_json(i);
      row["seed_fitness"] = seed_fitness(db, i);
      j["individuals"].push_back(row);
    }
    std::optional<FinalEvaluation> f = final_evaluation(db);
    j["final_evaluation"] = f ? to_json(*f) : json();
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  RunConfig c = parse_config(db.meta("config"), run + "/config.toml");
  fmt::print("run {}: {} on {}, {} operator, {} feedback, N={} K={} I={} p_m={}\n", run, strategy_name(c.run.strategy),
             c.run.task, operator_name(c.op), feedback_name(c.feedback.mode), c.run.generations,
             c.run.individuals, c.run.islands, c.run.mutation_probability);
  Statement g = db.db().prepare("SELECT generation, phase, best, mean, trained, failed FROM generations ORDER BY generation");
  fmt::print("\n{:>10}  {:<10} {:>9} {:>9} {:>7} {:>6}\n", "generation", "phase", "best", "mean", "trained", "failed");
  while (g.step()) {
    fmt::print("{:>10}  {:<10} {:>9} {:>9} {:>7} {:>6}\n", g.integer(0), g.text(1), fit(g.optional_real(2)),
               fit(g.optional_real(3)), g.is_null(4) ? 0 : g.integer(4), g.is_null(5) ? 0 : g.integer(5));
  }
  fmt::print("\n{:>4} {:>3} {:>4} {:>6} {:<26} {:<9} {:>9} {:>9} {:>4}  parents\n", "id", "gen", "slot", "island",
             "operator", "status", "fitness", "raw", "sel");
  for (const Individual& i : all) {
    fmt::print("{:>4} {:>3} {:>4} {:>6} {:<26} {:<9} {:>9} {:>9} {:>4}  {}\n", i.id, i.generation, i.slot, i.island,
               i.op, status_name(i.status), fit(i.fitness), fit(i.raw_fitness),
               i.selected ? (*i.selected ? "yes" : "no") : "-", fmt::join(i.parents, ","));
    if (i.status == Status::Failed) fmt::print("       error: {}\n", i.error.substr(0, i.error.find('\n')));
    std::vector<double> seeds = seed_fitness(db, i);
    if (seeds.size() > 1) {
      MeanInterval m = bootstrap_mean(seeds, kIntervalLevel, 0, 0);  // mean and sd only: no resampling
      fmt::print("       seeds: {:.4g} (mean {:.4g}, sd {:.3g})\n", fmt::join(seeds, " "), m.mean, m.sd);
    }
  }
  if (std::optional<FinalEvaluation> f = final_evaluation(db)) print_final(*f);
  print_llm(db, rates);
  return 0;
}

int best(RunDb& db, const std::optional<std::string>& emit) {
  std::optional<Individual> b = best_of(db);
  if (!b) {
    std::cerr << "revolvec runs best: no individual of this run has a fitness yet\n";
    return 1;
  }
  if (emit) {
    if (*emit == "-") std::cout << b->program;
    else write_file_atomic(*emit, b->program);
    if (*emit != "-") fmt::print(stderr, "wrote individual {} (in-run fitness {:.6g}) to {}\n", b->id, *b->fitness, *emit);
    return 0;
  }
  std::optional<FinalEvaluation> f = final_evaluation(db);
  if (f && f->complete && f->best == b->id) {
    fmt::print("best: individual {} (generation {}, island {}, {}), re-evaluated fitness {}\n", b->id, b->generation,
               b->island, b->op, interval_text(f->scores.front().fresh));
    fmt::print("in-run fitness {:.6g}{}, which chose it among the {} re-evaluated\n", *b->fitness,
               b->raw_fitness ? fmt::format(" (automatic fitness {:.6g})", *b->raw_fitness) : "", f->scores.size());
    std::optional<Individual> lucky = in_run_best(db);
    if (lucky && lucky->id != b->id) {
      fmt::print("the in-run best was individual {} (in-run fitness {:.6g}); re-evaluated it scored less\n", lucky->id,
                 *lucky->fitness);
    }
  } else {
    fmt::print("best: individual {} (generation {}, island {}, {}), in-run fitness {:.6g}{}{}\n", b->id, b->generation,
               b->island, b->op, *b->fitness,
               b->raw_fitness ? fmt::format(" (automatic fitness {:.6g})", *b->raw_fitness) : "",
               f ? " (the final re-evaluation is not complete)" : " (not re-evaluated)");
  }
  if (!b->train_dir.empty()) fmt::print("training: {}\n", b->train_dir);
  if (!b->feedback.empty()) fmt::print("feedback:\n{}\n", b->feedback);
  fmt::print("\n{}", b->program);
  return 0;
}

void print_lineage(RunDb& db, int64_t id, int depth, std::map<int64_t, bool>& seen) {
  std::optional<Individual> i = db.find(id);
  if (!i) return;
  fmt::print("{}#{} gen {} {} fitness {}{}{}\n", std::string(static_cast<std::size_t>(depth) * 2, ' '), i->id,
             i->generation, i->op, fit(i->fitness), i->operator_note.empty() ? "" : ": ", i->operator_note);
  if (seen[id]) return;
  seen[id] = true;
  for (int64_t p : i->parents) print_lineage(db, p, depth + 1, seen);
}

int list_runs(const std::string& root) {
  if (!fs::is_directory(root)) {
    std::cerr << "revolvec runs list: no directory " << root << "\n";
    return 2;
  }
  fmt::print("{:<32} {:<9} {:<15} {:>11} {:>9}\n", "run", "env", "strategy", "generations", "best");
  for (const auto& e : fs::directory_iterator(root)) {
    if (!fs::exists(e.path() / "run.db")) continue;
    try {
      RunDb db = RunDb::open((e.path() / "run.db").string());
      RunConfig c = parse_config(db.meta("config"), "config");
      Statement s = db.db().prepare("SELECT COUNT(*) FROM generations WHERE phase = 'done'");
      s.step();
      std::optional<Individual> b = best_of(db);
      fmt::print("{:<32} {:<9} {:<15} {:>5} of {:<3} {:>9}\n", e.path().filename().string(), c.run.task,
                 strategy_name(c.run.strategy), s.integer(0), c.run.generations, b ? fit(b->fitness) : "-");
    } catch (const std::exception& ex) {
      fmt::print("{:<32} (unreadable: {})\n", e.path().filename().string(), ex.what());
    }
  }
  return 0;
}

}  // namespace

int run_runs(const RunsArgs& args) {
  try {
    if (args.action == "list") return list_runs(args.run.empty() ? "runs" : args.run);
    RunDir dir(args.run);
    RunDb db = RunDb::open(dir.db_path());
    if (args.action == "show") return show(db, dir.root(), args.json);
    if (args.action == "best") return best(db, args.emit);
    if (args.action == "calls") return calls(db);
    if (args.action == "lineage") {
      std::optional<Individual> start = args.individual ? db.find(*args.individual) : best_of(db);
      if (!start) {
        std::cerr << "revolvec runs lineage: no such individual\n";
        return 1;
      }
      std::map<int64_t, bool> seen;
      print_lineage(db, start->id, 0, seen);
      return 0;
    }
    if (args.action == "close-round") {
      std::optional<FeedbackRound> round = open_feedback_round(db);
      if (!round) {
        std::cerr << "revolvec runs close-round: no feedback round is open\n";
        return 1;
      }
      close_round_rated(db, round->generation, run_rating_method(db));
      fmt::print("closed feedback round {} ({} comparisons in the run)\n", round->generation, comparisons(db).size());
      return 0;
    }
    std::cerr << "revolvec runs: unknown action " << args.action << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "revolvec runs " << args.action << ": " << e.what() << "\n";
    return 2;
  }
}

int run_diff_individuals(const std::string& run, int64_t a, int64_t b, bool as_json, bool color) {
  try {
    RunDir dir(run);
    RunDb db = RunDb::open(dir.db_path());
    std::optional<Individual> x = db.find(a), y = db.find(b);
    if (!x || !y) {
      std::cerr << fmt::format("revolvec diff: the run has no individual {}\n", !x ? a : b);
      return 2;
    }
    FrontendOptions o;
    o.check = false;
    FrontendResult px = check_text(fmt::format("#{}", a), x->program, envs::builtin_schemas(), o);
    FrontendResult py = check_text(fmt::format("#{}", b), y->program, envs::builtin_schemas(), o);
    if (!px.syntax || !py.syntax) {
      std::cerr << "revolvec diff: an individual has no program (it was invalid)\n";
      return 2;
    }
    ProgramDiff d = diff_programs(*px.syntax, *py.syntax);
    DiffRenderOptions r{color, fmt::format("#{} ({})", a, x->op), fmt::format("#{} ({})", b, y->op)};
    std::cout << (as_json ? render_diff_json(d, r) + "\n" : render_diff_text(d, r));
    return d.identical() ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "revolvec diff: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace rv::cli
