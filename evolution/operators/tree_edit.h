// Small tools for editing reward programs as syntax trees, shared by the
// offline mutation and crossover operators: walking expressions, the names
// a statement defines and reads, renaming, building nodes, and tidying a
// program after an edit (dropping lets and inputs nobody reads, so an
// operator's output is as clean as what a person would write).
#pragma once

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "compiler/schema/schema.h"
#include "compiler/syntax/ast.h"

namespace rv::evo::tree {

using syntax::Expr;
using syntax::ExprPtr;
using syntax::Program;
using syntax::Stmt;

// Pre-order over every node of `e`.
void walk(Expr& e, const std::function<void(Expr&)>& fn);
void walk(const Expr& e, const std::function<void(const Expr&)>& fn);
// Every expression slot of a statement (values, conditions), nested blocks included.
void for_each_expr(Stmt& s, const std::function<void(ExprPtr&)>& fn);
void for_each_expr(Program& p, const std::function<void(ExprPtr&)>& fn);

std::set<std::string> names_read(const Expr& e);
std::set<std::string> names_read(const Stmt& s);
// Names a statement defines (for an `if`: every name defined in any branch).
std::set<std::string> names_defined(const Stmt& s);
// Every name the program defines or takes as input.
std::set<std::string> all_names(const Program& p);

// Renames definitions and uses.
void rename(Stmt& s, const std::map<std::string, std::string>& names);
// Replaces every read of `name` with a copy of `with`.
void replace_reads(Program& p, const std::string& name, const Expr& with);

// `base`, `base_2`, `base_3`, ...: the first not in `taken`.
std::string fresh_name(const std::string& base, const std::set<std::string>& taken);

ExprPtr number(double v);  // a float literal, negative values as a negation
ExprPtr name(const std::string& n);
ExprPtr call(const std::string& callee, std::vector<ExprPtr> args);
ExprPtr binary(syntax::BinaryOp op, ExprPtr a, ExprPtr b);
ExprPtr negate(ExprPtr a);
Stmt let_stmt(const std::string& n, ExprPtr value);

// Adds an input parameter for a schema variable when the header lacks it.
void ensure_input(Program& p, const SchemaVariable& v);
// Drops lets no statement reads and inputs nothing reads (repeatedly).
void tidy(Program& p);

}  // namespace rv::evo::tree
