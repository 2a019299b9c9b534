#include "evolution/operators/gp_crossover.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "evolution/operators/tree_edit.h"

namespace rv::evo {

using namespace syntax;

namespace {

// Index of the top-level statement defining `name`, or -1.
long defining(const Program& p, const std::string& name) {
  for (std::size_t k = 0; k < p.body.statements.size(); ++k) {
    if (tree::names_defined(p.body.statements[k]).contains(name)) return static_cast<long>(k);
  }
  return -1;
}

Stmt copy_stmt(const Stmt& s) {
  // Statements hold unique_ptrs: copy through a one-statement program clone.
  Stmt out;
  out.comments = s.comments;
  std::visit(
      [&](const auto& n) {
        using T = std::decay_t<decltype(n)>;
        if constexpr (std::is_same_v<T, LetStmt>) {
          out.node = LetStmt{n.name, {}, clone(*n.value), false};
        } else if constexpr (std::is_same_v<T, ComponentStmt>) {
          out.node = ComponentStmt{n.name, {}, clone(*n.value)};
        } else if constexpr (std::is_same_v<T, TotalStmt>) {
          out.node = TotalStmt{clone(*n.value)};
        } else if constexpr (std::is_same_v<T, SuccessStmt>) {
          out.node = SuccessStmt{clone(*n.value), n.name_span};
        } else {
          IfStmt i;
          for (const ExprPtr& c : n.conditions) i.conditions.push_back(clone(*c));
          auto copy_block = [](const Block& b) {
            Block nb;
            for (const Stmt& t : b.statements) nb.statements.push_back(copy_stmt(t));
            nb.closing_comments = b.closing_comments;
            return nb;
          };
          for (const Block& b : n.blocks) i.blocks.push_back(copy_block(b));
          if (n.else_block) i.else_block = copy_block(*n.else_block);
          out.node = std::move(i);
        }
      },
      s.node);
  return out;
}

bool same_stmt(const Stmt& x, const Stmt& y) {
  Program px, py;
  px.body.statements.push_back(copy_stmt(x));
  py.body.statements.push_back(copy_stmt(y));
  return equal(px, py);
}

// Brings B's statement `k` (and, first, the statements it depends on) into
// the child before `at`; returns the renames applied to B's names.
class Transplant {
 public:
  Transplant(Program& child, const Program& b) : child_(child), b_(b) {}

  // Copies B's top-level statement `k` with its dependencies; the copy of
  // `k` itself is returned (not inserted) so the caller places it.
  Stmt take(std::size_t k, std::size_t& at) {
    Stmt s = copy_stmt(b_.body.statements[k]);
    std::set<std::string> own = tree::names_defined(s);
    for (const std::string& n : tree::names_read(s)) {
      if (own.contains(n)) continue;
      bring_dependency(n, at);
    }
    tree::rename(s, renames_);
    return s;
  }

  void add_inputs(const Stmt& s) {
    for (const std::string& n : tree::names_read(s)) {
      for (const Param& q : b_.params) {
        if (q.name != n) continue;
        bool present = std::any_of(child_.params.begin(), child_.params.end(),
                                   [&](const Param& c) { return c.name == n; });
        if (!present) child_.params.push_back(Param{q.name, {}, q.type, {}});
      }
    }
  }

 private:
  void bring_dependency(const std::string& n, std::size_t& at) {
    if (done_.contains(n)) return;
    done_.insert(n);
    long k = defining(b_, n);
    if (k < 0) return;  // an input
    const Stmt& src = b_.body.statements[static_cast<std::size_t>(k)];
    if (!src.as<LetStmt>()) return;  // components read from B stay as names and may fail the check
    long mine = defining(child_, n);
    if (mine >= 0 && same_stmt(child_.body.statements[static_cast<std::size_t>(mine)], src)) return;
    Stmt copy = take(static_cast<std::size_t>(k), at);
    if (mine >= 0) {
      std::string fresh = tree::fresh_name(n + "_b", tree::all_names(child_));
      renames_[n] = fresh;
      tree::rename(copy, {{n, fresh}});
    }
    add_inputs(copy);
    child_.body.statements.insert(child_.body.statements.begin() + static_cast<std::ptrdiff_t>(at),
                                  std::move(copy));
    ++at;
  }

  Program& child_;
  const Program& b_;
  std::map<std::string, std::string> renames_;
  std::set<std::string> done_;
};

std::size_t total_position(const Program& p) {
  for (std::size_t k = 0; k < p.body.statements.size(); ++k) {
    if (p.body.statements[k].as<TotalStmt>()) return k;
  }
  return p.body.statements.size();
}

TotalStmt* explicit_total(Program& p) {
  for (Stmt& s : p.body.statements) {
    if (auto* t = std::get_if<TotalStmt>(&s.node)) return t;
  }
  return nullptr;
}

// B's components that are whole top-level statements (an `if` defining
// several names is not transplanted).
std::vector<std::string> movable_components(const Program& b) {
  std::vector<std::string> out;
  for (const Stmt& s : b.body.statements) {
    if (const auto* c = s.as<ComponentStmt>()) out.push_back(c->name);
  }
  return out;
}

}  // namespace

std::optional<CrossoverDone> crossover_programs(Program& a, const Program& b, Rng& rng) {
  std::vector<std::string> from_b = movable_components(b);
  if (from_b.empty()) return std::nullopt;
  std::vector<std::string> chosen;
  for (const std::string& c : from_b) {
    if (rng.uniform() < 0.5) chosen.push_back(c);
  }
  if (chosen.empty()) chosen.push_back(from_b[rng.below(from_b.size())]);
  std::vector<std::string> notes;
  for (const std::string& c : chosen) {
    long mine = defining(a, c);
    if (mine >= 0 && !a.body.statements[static_cast<std::size_t>(mine)].as<ComponentStmt>()) continue;
    Transplant t(a, b);
    std::size_t at = mine >= 0 ? static_cast<std::size_t>(mine) : total_position(a);
    Stmt s = t.take(static_cast<std::size_t>(defining(b, c)), at);
    t.add_inputs(s);
    if (mine >= 0) {
      a.body.statements[at] = std::move(s);
      notes.push_back(fmt::format("{} (replaced)", c));
    } else {
      a.body.statements.insert(a.body.statements.begin() + static_cast<std::ptrdiff_t>(at), std::move(s));
      if (TotalStmt* total = explicit_total(a)) total->value = tree::binary(BinaryOp::Add, std::move(total->value), tree::name(c));
      notes.push_back(fmt::format("{} (added)", c));
    }
  }
  if (notes.empty()) return std::nullopt;
  std::string dropped;
  std::vector<std::string> only_a;
  for (const Stmt& s : a.body.statements) {
    if (const auto* c = s.as<ComponentStmt>(); c && std::find(from_b.begin(), from_b.end(), c->name) == from_b.end()) {
      only_a.push_back(c->name);
    }
  }
  if (!only_a.empty() && rng.uniform() < 0.3) {
    std::string d = only_a[rng.below(only_a.size())];
    a.body.statements.erase(a.body.statements.begin() + defining(a, d));
    ExprPtr zero = tree::number(0.0);
    tree::replace_reads(a, d, *zero);
    dropped = fmt::format("; dropped {}", d);
  }
  tree::tidy(a);
  return CrossoverDone{fmt::format("from the second parent: {}{}", fmt::join(notes, ", "), dropped)};
}

}  // namespace rv::evo
