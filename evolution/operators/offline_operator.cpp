#include "evolution/operators/offline_operator.h"

#include <fmt/format.h>

#include "compiler/diagnostics/render.h"
#include "compiler/frontend.h"
#include "compiler/generate/random_program.h"
#include "compiler/syntax/printer.h"
#include "evolution/algorithm/sampling.h"
#include "evolution/operators/gp_crossover.h"
#include "evolution/operators/gp_mutation.h"

namespace rv::evo {

namespace {

constexpr int kDraws = 40;  // edits tried before the operator gives up

// Parses a parent (always a program that checked when it was stored).
std::optional<syntax::Program> parse(const std::string& text) {
  FrontendOptions o;
  o.check = false;
  FrontendResult r = check_text("parent.rv", text, SchemaLibrary{}, o);
  if (!r.ok() || !r.syntax) return std::nullopt;
  return std::move(r.syntax);
}

// The canonical text when it checks without errors.
std::optional<std::string> checked_text(const syntax::Program& p, const SchemaLibrary& schemas,
                                        std::string* diagnostics) {
  std::string text = syntax::print_program(p);
  FrontendOptions o;
  o.lint = false;
  FrontendResult r = check_text("child.rv", text, schemas, o);
  if (r.ok()) return text;
  if (diagnostics) {
    *diagnostics = render_json(r.diags.sorted(), r.source ? &*r.source : nullptr, "child.rv");
  }
  return std::nullopt;
}

Proposal failed(const std::string& op, const std::string& why) {
  Proposal p;
  p.op = op;
  p.diagnostics = why;
  return p;
}

Proposal accepted(std::string op, std::string text, std::string note, std::string key) {
  Proposal p;
  p.ok = true;
  p.op = std::move(op);
  p.program = std::move(text);
  p.note = std::move(note);
  p.key = std::move(key);
  return p;
}

// The child's key when the run does not have it yet (and claims it): a
// child equal to a program the run trained is drawn again.
std::optional<std::string> fresh(const OperatorRequest& r, const std::string& text) {
  std::optional<std::string> key = program_key_of(text);
  if (!key) return std::nullopt;
  if (r.known && r.known->claim(*key)) return std::nullopt;
  return key;
}

}  // namespace

OfflineOperator::OfflineOperator(const std::string& task, OfflineSection options)
    : task_(envs::load_task(task)), schema_(&*task_->spec().schema), options_(options) {}

Proposal OfflineOperator::propose(const OperatorRequest& r) {
  switch (r.kind) {
    case OperationKind::Init: return initialise(r);
    case OperationKind::Mutation: return mutate(r);
    case OperationKind::Crossover: return crossover(r);
    case OperationKind::Reflection: {  // Eureka without a model: a mutation of the best (docs/evolution.md)
      Proposal p = mutate(r);
      if (p.ok) p.note = "eureka with the offline operator: " + p.note;
      return p;
    }
  }
  return failed("?", "unknown operation");
}

Proposal OfflineOperator::initialise(const OperatorRequest& r) {
  Rng rng(r.seed);
  const std::string& expert = task_->expert_program();
  auto base = parse(expert);
  if (!base) return failed("init:expert", "the expert reward does not parse");
  if (r.slot == 0 && r.attempt == 0) {
    auto text = checked_text(*base, task_->schemas(), nullptr);
    auto key = text ? fresh(r, *text) : std::nullopt;
    if (key) return accepted("init:expert", *text, "the environment's expert reward", *key);
  }
  if (rng.uniform() < options_.random_init_fraction) {
    GeneratorOptions g;
    g.max_depth = 2;
    g.max_inputs = 3;
    g.max_lets = 2;
    g.max_components = 3;
    g.if_statement_probability = 0.1;
    g.geometry = false;  // the proposals of a seed stay what they were before the geometry built-ins
    g.arrays = false;    // ... and before matrices and masks
    for (int k = 0; k < kDraws; ++k) {
      syntax::Program p = random_program(*schema_, rng.next(), g);
      p.name = fmt::format("random_{}_{}", r.generation, r.slot);
      auto text = checked_text(p, task_->schemas(), nullptr);
      auto key = text ? fresh(r, *text) : std::nullopt;
      if (key) return accepted("init:random", *text, "a random program from the generator", *key);
    }
  }
  for (int k = 0; k < kDraws; ++k) {
    syntax::Program p = syntax::Program(std::move(*parse(expert)));
    int edits = 1 + static_cast<int>(rng.below(3));
    std::vector<std::string> notes;
    for (int e = 0; e < edits; ++e) {
      if (auto m = mutate_program(p, *schema_, rng, options_.constant_sigma)) notes.push_back(m->note);
    }
    auto text = checked_text(p, task_->schemas(), nullptr);
    auto key = !notes.empty() && text && *text != *checked_text(*base, task_->schemas(), nullptr) ? fresh(r, *text) : std::nullopt;
    if (key) {
      return accepted("init:expert-mutated", *text, fmt::format("the expert reward, {}", fmt::join(notes, "; ")), *key);
    }
  }
  return failed("init:expert-mutated", fmt::format("no mutation of the expert reward checked in {} draws", kDraws));
}

Proposal OfflineOperator::mutate(const OperatorRequest& r) {
  if (r.parents.empty()) return failed("mutation", "mutation needs a parent");
  auto parent = parse(r.parents[0].program);
  if (!parent) return failed("mutation", "the parent program does not parse");
  std::string parent_text = syntax::print_program(*parent);
  Rng rng(r.seed);
  std::string last = "no mutation applied";
  for (int k = 0; k < kDraws; ++k) {
    syntax::Program p = std::move(*parse(parent_text));
    auto m = mutate_program(p, *schema_, rng, options_.constant_sigma);
    if (!m) continue;
    auto text = checked_text(p, task_->schemas(), &last);
    auto key = text && *text != parent_text ? fresh(r, *text) : std::nullopt;
    if (key) return accepted("mutation:" + m->kind, *text, m->note, *key);
  }
  return failed("mutation", fmt::format("no mutation checked in {} draws; last: {}", kDraws, last));
}

Proposal OfflineOperator::crossover(const OperatorRequest& r) {
  if (r.parents.size() < 2) return failed("crossover", "crossover needs two parents");
  auto a = parse(r.parents[0].program);
  auto b = parse(r.parents[1].program);
  if (!a || !b) return failed("crossover", "a parent program does not parse");
  std::string a_text = syntax::print_program(*a), b_text = syntax::print_program(*b);
  Rng rng(r.seed);
  std::string last = "no component could be exchanged";
  for (int k = 0; k < kDraws; ++k) {
    syntax::Program child = std::move(*parse(a_text));
    auto done = crossover_programs(child, *b, rng);
    if (!done) continue;
    auto text = checked_text(child, task_->schemas(), &last);
    auto key = text && *text != a_text && *text != b_text ? fresh(r, *text) : std::nullopt;
    if (key) return accepted("crossover", *text, done->note, *key);
  }
  // Parents too alike (or incompatible) to exchange anything: mutate the first.
  OperatorRequest m = r;
  m.kind = OperationKind::Mutation;
  m.parents.resize(1);
  Proposal p = mutate(m);
  if (p.ok) {
    p.op = "crossover-fallback:" + p.op.substr(p.op.find(':') + 1);
    p.note = "crossover found nothing to exchange, mutated the first parent instead: " + p.note;
  }
  return p;
}

}  // namespace rv::evo
