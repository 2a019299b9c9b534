// Statements and scopes of the checker: the header against the schema, let /
// component / total definitions, and the lowering of statement-level `if`.
#include <fmt/format.h>

#include <algorithm>

#include "compiler/check/checker.h"
#include "compiler/support/text.h"

namespace rv {

std::optional<checked::Program> check_program(const syntax::Program& program,
                                              const CheckContext& context, Diagnostics& diags) {
  return check_detail::Checker(program, context, diags).run();
}

namespace check_detail {

Checker::Checker(const syntax::Program& program, const CheckContext& context, Diagnostics& diags)
    : program_(program), context_(context), diags_(diags) {
  poisoned_.insert(context.unparsed_names.begin(), context.unparsed_names.end());
}

std::optional<checked::Program> Checker::run() {
  out_.name = program_.name;
  out_.env = program_.env;
  scopes_.emplace_back();
  collect_definitions(program_.body);
  header();
  block(program_.body);
  finish();
  attach_success();
  if (diags_.has_errors()) return std::nullopt;
  return std::move(out_);
}

// ------------------------------------------------------------------ header

void Checker::header() {
  const Schema* schema = context_.schema;
  if (!schema) {
    Diagnostic& d = diags_.error("RV1001", program_.env_span,
                                 "unknown environment `" + program_.env + "`");
    std::vector<std::string> near = nearest_names(program_.env, context_.known_envs);
    if (!near.empty()) d.suggest(near[0], "did you mean " + quoted_list(near) + "?");
    if (!context_.known_envs.empty()) {
      d.note("known environments: " + quoted_list(context_.known_envs, "and"));
    }
    d.help("for a task folder of your own, check with `--task DIR`");
  } else {
    out_.slot_count = schema->slot_count;
  }
  for (const syntax::Param& p : program_.params) param(p);
}

std::optional<Type> Checker::annotated_type(const syntax::Param& p, const SchemaVariable* decl) {
  const syntax::TypeName& t = p.type;
  std::string written = t.base + (t.length ? "[" + *t.length + "]" : "");
  std::optional<Type> type = parse_type(written);
  if (type) return type;
  Diagnostic& d = diags_.error("RV2014", t.span, "`" + written + "` is not a type");
  if (decl) {
    d.suggest(to_string(decl->type),
              "`" + p.name + "` is declared as `" + to_string(decl->type) + "`");
  } else if (t.base == "float" && t.length && t.length->empty()) {
    d.help("a vector type needs its length, as in `float[4]`");
  } else {
    d.help("types are `float`, `int`, `bool`, `float[N]` and `float[N, M]`");
  }
  return std::nullopt;
}

void Checker::param(const syntax::Param& p) {
  const Schema* schema = context_.schema;
  const SchemaVariable* decl = schema ? schema->find(p.name) : nullptr;
  std::optional<Type> type = annotated_type(p, decl);
  if (lookup(p.name)) {
    diags_.error("RV1004", p.name_span, "input `" + p.name + "` is listed twice");
    return;
  }
  if (schema && !decl) {
    Diagnostic& d = diags_.error("RV1002", p.name_span,
                                 "`" + p.name + "` is not a variable of `" + schema->name + "`");
    std::vector<std::string> all = schema->names();
    std::vector<std::string> near = nearest_names(p.name, all);
    if (!near.empty()) d.suggest(near[0], "did you mean " + quoted_list(near) + "?");
    if (all.size() <= 40) {
      d.note("`" + schema->name + "` declares " + quoted_list(all, "and"));
    } else {
      d.note("`revolvec envs show " + schema->name + "` lists its " +
             std::to_string(all.size()) + " variables");
    }
    poisoned_.insert(p.name);
    return;
  }
  if (decl && type && *type != decl->type) {
    poisoned_.insert(p.name);  // its uses would only repeat the mismatch
    Diagnostic& d = diags_.error("RV1003", p.type.span,
                                 "`" + p.name + "` is declared as `" + to_string(decl->type) +
                                     "`, not `" + to_string(*type) + "`");
    d.suggest(to_string(decl->type), "write `" + p.name + ": " + to_string(decl->type) + "`");
    if (!decl->description.empty()) {
      d.note("`" + p.name + "`: " + decl->description +
             (decl->unit.empty() ? "" : " (" + decl->unit + ")"));
    }
    return;
  }
  if (!type && !decl) {
    poisoned_.insert(p.name);
    return;
  }
  checked::Input in{p.name, decl ? decl->type : *type, 0, p.name_span, false};
  if (decl) {
    in.slot = decl->slot;
  } else {  // no schema: lay the inputs out in the order written
    in.slot = out_.slot_count;
    out_.slot_count += in.type.width();
  }
  scopes_.back().names[p.name] = Binding{true, static_cast<uint32_t>(out_.inputs.size()),
                                         in.type, p.name_span, false};
  out_.inputs.push_back(std::move(in));
}

// ------------------------------------------------------------------ statements

void Checker::collect_definitions(const syntax::Block& b) {
  for (const syntax::Stmt& s : b.statements) {
    if (const auto* l = s.as<syntax::LetStmt>()) defined_anywhere_.emplace(l->name, l->name_span);
    if (const auto* c = s.as<syntax::ComponentStmt>()) {
      defined_anywhere_.emplace(c->name, c->name_span);
      writes_reward_ = true;
    }
    writes_reward_ |= s.as<syntax::TotalStmt>() != nullptr;
    if (const auto* i = s.as<syntax::IfStmt>()) {
      for (const syntax::Block& inner : i->blocks) collect_definitions(inner);
      if (i->else_block) collect_definitions(*i->else_block);
    }
  }
}

void Checker::block(const syntax::Block& b) {
  for (const syntax::Stmt& s : b.statements) {
    if (diags_.full()) return;
    statement(s);
  }
}

void Checker::statement(const syntax::Stmt& s) {
  if (const auto* l = s.as<syntax::LetStmt>()) {
    let_stmt(*l);
  } else if (const auto* c = s.as<syntax::ComponentStmt>()) {
    component_stmt(*c);
  } else if (const auto* t = s.as<syntax::TotalStmt>()) {
    total_stmt(*t, s.span);
  } else if (const auto* u = s.as<syntax::SuccessStmt>()) {
    success_stmt(*u);
  } else if (const auto* i = s.as<syntax::IfStmt>()) {
    if_stmt(*i, s.span);
  }
}

void Checker::let_stmt(const syntax::LetStmt& s) {
  ExprPtr value = expr(*s.value);
  define(s.name, Definition::Kind::Let, std::move(value), s.name_span, s.from_assignment);
}

void Checker::component_stmt(const syntax::ComponentStmt& s) {
  ExprPtr value = expr(*s.value);
  if (value && !(value->type.is_scalar() && value->type.is_numeric())) {
    Diagnostic& d = diags_.error("RV2010", s.value->span,
                                 "component `" + s.name + "` is a " + to_string(value->type) +
                                     ", not a number");
    if (value->type.is_bool()) d.help("convert it: `float(...)` or `if ... then 1.0 else 0.0`");
    else d.help("reduce the vector, e.g. with `sum`, `mean` or `norm`");
    value = nullptr;
  }
  if (value) value = to_float(std::move(value));
  define(s.name, Definition::Kind::Component, std::move(value), s.name_span);
}

void Checker::total_stmt(const syntax::TotalStmt& s, SourceSpan span) {
  ExprPtr value = expr(*s.value);
  if (value && !(value->type.is_scalar() && value->type.is_numeric())) {
    diags_.error("RV2011", s.value->span, "`total` is a " + to_string(value->type) + ", not a number")
        .help(value->type.is_bool() ? "convert it with `float(...)`"
                                    : "reduce the vector with `sum`, `mean` or `norm`");
    value = nullptr;
  }
  if (value) value = to_float(std::move(value));
  define_total(std::move(value), span);
}

// `success = c`: once, at the top level, a bool.
void Checker::success_stmt(const syntax::SuccessStmt& s) {
  ExprPtr value = expr(*s.value);
  if (scopes_.size() > 1) {
    diags_.error("RV2015", s.name_span, "`success` is set inside an `if`")
        .help("set it once, outside: `success = if c then a else b`, or combine the conditions with `and`/`or`");
    return;
  }
  if (success_span_) {
    diags_.error("RV2015", s.name_span, "`success` is set twice")
        .note(fmt::format("it is set on line {}; a program has one success output", success_span_->line));
    return;
  }
  success_span_ = s.name_span;
  if (value && !value->type.is_bool()) {
    Diagnostic& d = diags_.error("RV2015", s.value->span, "`success` is a " + to_string(value->type) + ", not a bool");
    if (value->type.is_mask()) d.help("reduce the mask: `all(m)` (every element) or `any(m)` (some element)");
    else d.help("compare: `success = latch_angle > 1.35`, say");
    return;
  }
  success_ = std::move(value);
}

// The success output becomes the last component, 1.0 or 0.0, after the
// total has been summed (it is no reward term).
void Checker::attach_success() {
  if (!success_span_) return;
  for (const checked::Component& c : out_.components) {
    if (c.name == "success") {
      diags_.error("RV2015", c.span, "a component is named `success` beside the success output")
          .note(fmt::format("the success output is set on line {}; its statistics go by the name `success`",
                            success_span_->line))
          .help("rename the component, such as `success_bonus`");
      return;
    }
  }
  if (!success_) return;
  SourceSpan span = *success_span_;
  NodeBuilder g(span);
  ExprPtr value = g.call(BuiltinId::ToFloat, Type::float_(), NodeBuilder::one(std::move(success_)));
  uint32_t local = add_local("success", checked::LocalKind::Component, std::move(value), span);
  out_.components.push_back(checked::Component{"success", local, span, true});
}

// ------------------------------------------------------------------ scopes

const Binding* Checker::lookup(const std::string& name) const {
  for (auto it = scopes_.rbegin(); it != scopes_.rend(); ++it) {
    auto found = it->names.find(name);
    if (found != it->names.end()) return &found->second;
  }
  return nullptr;
}

bool Checker::check_unique(const std::string& name, SourceSpan span, bool quiet) {
  const Binding* existing = lookup(name);
  if (!existing) return true;
  if (!quiet) {
    std::string what = existing->is_input ? "an input" : existing->is_component ? "a component" : "a `let`";
    diags_.error("RV1006", span, "`" + name + "` is already defined")
        .note(fmt::format("`{}` is {} defined on line {}", name, what, existing->span.line))
        .help("names cannot be redefined; choose a new name");
  }
  return false;
}

uint32_t Checker::add_local(std::string name, checked::LocalKind kind, ExprPtr value,
                            SourceSpan span) {
  out_.locals.push_back(checked::Local{std::move(name), kind, std::move(value), span});
  return static_cast<uint32_t>(out_.locals.size() - 1);
}

void Checker::define(const std::string& name, Definition::Kind kind, ExprPtr value,
                     SourceSpan span, bool quiet_duplicate) {
  if (!check_unique(name, span, quiet_duplicate)) return;
  if (!value) {
    poisoned_.insert(name);
    scopes_.back().defs.push_back(Definition{kind, name, 0, nullptr, Type{}, span, false});
    return;
  }
  bool component = kind == Definition::Kind::Component;
  bool top = scopes_.size() == 1;
  Type type = value->type;
  checked::LocalKind local_kind = !top ? checked::LocalKind::Branch
                                  : component ? checked::LocalKind::Component
                                              : checked::LocalKind::Let;
  uint32_t local = add_local(top ? name : name + "#" + std::to_string(out_.locals.size()),
                             local_kind, std::move(value), span);
  scopes_.back().names[name] = Binding{false, local, type, span, component};
  scopes_.back().defs.push_back(Definition{kind, name, local, nullptr, type, span, true});
  if (component && top) {
    if (out_.components.size() == kMaxComponents) {
      diags_.error("RV1014", span, fmt::format("more than {} components", kMaxComponents))
          .help("combine related terms into one component");
    }
    out_.components.push_back(checked::Component{name, local, span});
  }
  poisoned_.erase(name);
}

void Checker::define_total(ExprPtr value, SourceSpan span) {
  for (const Scope& s : scopes_) {
    if (s.has_total) {
      diags_.error("RV1009", span, "`total` is defined more than once")
          .help("compute intermediate values with `let` and define `total` once");
      return;
    }
  }
  Scope& scope = scopes_.back();
  scope.has_total = true;
  bool valid = value != nullptr;
  scope.defs.push_back(Definition{Definition::Kind::Total, "total", 0, std::move(value),
                                  Type::float_(), span, valid});
  if (scopes_.size() == 1) {
    out_.total = std::move(scope.defs.back().total);
    out_.total_span = span;
  }
}

// ------------------------------------------------------------------ statement if

void Checker::if_stmt(const syntax::IfStmt& s, SourceSpan span) {
  std::vector<ExprPtr> conditions;
  for (const syntax::ExprPtr& c : s.conditions) {
    ExprPtr cond = condition(*c, "`if`");
    conditions.push_back(cond ? shared_operand(std::move(cond)) : nullptr);
  }
  std::vector<Scope> branches;
  for (const syntax::Block& b : s.blocks) branches.push_back(branch(b));
  if (s.else_block) branches.push_back(branch(*s.else_block));
  merge_branches(conditions, branches, s.else_block.has_value(), span);
}

Scope Checker::branch(const syntax::Block& b) {
  scopes_.emplace_back();
  block(b);
  Scope scope = std::move(scopes_.back());
  scopes_.pop_back();
  return scope;
}

void Checker::merge_branches(std::vector<ExprPtr>& conditions, std::vector<Scope>& branches,
                             bool has_else, SourceSpan span) {
  std::vector<std::string> names;
  for (const Scope& b : branches) {
    for (const Definition& d : b.defs) {
      if (std::find(names.begin(), names.end(), d.name) == names.end()) names.push_back(d.name);
    }
  }
  for (const std::string& name : names) merge_name(name, conditions, branches, has_else, span);
}

namespace {

Definition* find_def(Scope& s, const std::string& name) {
  for (Definition& d : s.defs) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

const char* kind_word(Definition::Kind k) {
  switch (k) {
    case Definition::Kind::Let: return "a `let`";
    case Definition::Kind::Component: return "a component";
    case Definition::Kind::Total: return "the total";
  }
  return "";
}

}  // namespace

void Checker::merge_name(const std::string& name, std::vector<ExprPtr>& conditions,
                         std::vector<Scope>& branches, bool has_else, SourceSpan span) {
  std::vector<Definition*> defs;
  for (Scope& b : branches) defs.push_back(find_def(b, name));
  Definition* first = *std::find_if(defs.begin(), defs.end(), [](auto* d) { return d; });
  bool everywhere = has_else && std::all_of(defs.begin(), defs.end(), [](auto* d) { return d; });
  if (!everywhere) {
    report_partial(*first, name, has_else, span);
    return;
  }
  bool valid = true;
  std::optional<Type> type = first->type;
  for (const Definition* d : defs) {
    if (d->kind != first->kind) {
      diags_.error("RV1011", d->span, "`" + name + "` is " + kind_word(d->kind) +
                                          " here but " + kind_word(first->kind) +
                                          fmt::format(" on line {}", first->span.line));
      return;
    }
    valid &= d->valid;
    if (valid && type) type = unify(*type, d->type);
  }
  for (const ExprPtr& c : conditions) valid &= c != nullptr;
  if (valid && !type) {
    std::vector<std::string> types;
    for (const Definition* d : defs) types.push_back(to_string(d->type));
    diags_.error("RV2005", first->span,
                 "`" + name + "` has different types on the branches of this `if`")
        .note("types: " + quoted_list(types, "and"));
    valid = false;
  }
  ExprPtr merged;
  if (valid) {
    merged = branch_value(*defs.back(), *type);
    for (std::size_t k = conditions.size(); k-- > 0;) {
      std::vector<ExprPtr> args;
      args.push_back(clone_leaf(*conditions[k]));
      args.push_back(branch_value(*defs[k], *type));
      args.push_back(std::move(merged));
      merged = make_node(Op::Select, *type, span, std::move(args));
    }
  }
  if (first->kind == Definition::Kind::Total) {
    define_total(std::move(merged), span);
  } else {
    define(name, first->kind, std::move(merged), first->span, true);
  }
}

ExprPtr Checker::branch_value(Definition& d, Type type) {
  if (d.kind == Definition::Kind::Total) return std::move(d.total);
  ExprPtr ref = make_node(Op::Local, d.type, d.span);
  ref->local = d.local;
  return coerce(std::move(ref), type);
}

void Checker::report_partial(const Definition& first, const std::string& name, bool has_else,
                             SourceSpan span) {
  if (first.kind == Definition::Kind::Let) {
    branch_only_.emplace(name, span);
    return;
  }
  bool total = first.kind == Definition::Kind::Total;
  std::string what = total ? "`total`" : "component `" + name + "`";
  diags_.error("RV1011", first.span, what + " is set on some branches of this `if` only")
      .note(has_else ? "some branches do not define it" : "the `if` has no `else` branch")
      .help(total ? "set `total` on every branch, including an `else`"
                  : "define it on every branch (e.g. `component " + name +
                        " = 0.0` in an `else` branch), or use a conditional expression");
}

// ------------------------------------------------------------------ finish

void Checker::finish() {
  if (!writes_reward_ && context_.after_syntax_errors) return;
  if (!writes_reward_) {
    diags_.error("RV1012", program_.name_span, "reward `" + program_.name + "` defines no reward")
        .help("add a `component NAME = ...` or a `total = ...`");
    return;
  }
  if (out_.components.empty() && !scopes_[0].has_total) return;  // errors reported already
  if (scopes_[0].has_total) return;
  out_.total_is_sum = true;
  ExprPtr sum;
  for (const checked::Component& c : out_.components) {
    ExprPtr ref = make_node(Op::Local, Type::float_(), c.span);
    ref->local = c.local;
    sum = sum ? make_node(Op::Add, Type::float_(), c.span, [&] {
      std::vector<ExprPtr> a;
      a.push_back(std::move(sum));
      a.push_back(std::move(ref));
      return a;
    }()) : std::move(ref);
  }
  out_.total = std::move(sum);
}

}  // namespace check_detail
}  // namespace rv
