"""Translate a Python reward function into a reward program (.rv).

Reward-design papers (Eureka, Text2Reward, REvolve) print their rewards as
Python functions over numpy or torch values that return the total and a
dictionary of components. This module reads such a function with the
standard library's `ast` module alone and writes the same computation in
the reward language: every assignment becomes a `let` (a reassigned name
gets a fresh one), an `if` statement becomes conditional expressions over
the names it changes, library calls become built-ins, and the returned
dictionary becomes `component` statements. What has no counterpart in the
language (loops over values, state kept between calls, objects of the
simulator, unknown helpers, other imports) is reported at its line and
column with an RV6xxx code, the import family of revolvec's diagnostics.

Run as a script (`revolvec import` does, with this file embedded):

    python3 importer.py REWARD.py --schema-json '{"schemas": [...]}'
    python3 importer.py REWARD.py --schema SCHEMAS.json

The schema description lists environments, each {"env": NAME, "variables":
[{"name": ..., "type": "float" | "int" | "bool" | "float[N]" |
"float[N, M]"}]}; with several, the one declaring every parameter is used.
The script prints one JSON object: {"rv": TEXT or null, "env": NAME,
"diagnostics": [{"line", "column", "end_column", "code", "message",
"help"}]} with 1-based columns counted in code points.
"""

import ast
import difflib
import json
import math
import re
import sys

# ------------------------------------------------------------------ values


class Failure(Exception):
    """A construct that cannot be translated; carries its diagnostic."""

    def __init__(self, node, code, message, help_text=""):
        super().__init__(message)
        self.node, self.code, self.message, self.help = node, code, message, help_text


class Expr:
    """An expression of the reward language with its type.

    kind: num, bool, ref, bin, unary, not, boolop, cmp, ifx, call, index, vec.
    base is float, int or bool; shape is () for a scalar, (n,) or (n, m).
    const holds the value when it is known while translating (for indices).
    """

    def __init__(self, kind, args, base, shape=(), const=None):
        self.kind, self.args, self.base, self.shape, self.const = kind, args, base, shape, const


class Let:
    """One `let` (or `component`) statement of the output."""

    def __init__(self, base_name, expr, line):
        self.base_name, self.expr, self.line = base_name, expr, line
        self.component = None  # the component's name once a returned key claims it
        self.name = None       # the name given when rendering


class DictVal:
    """A dictionary of reward components: key -> Expr, in insertion order."""

    def __init__(self, items, mutable_global=False):
        self.items = dict(items)
        self.mutable_global = mutable_global


class Module:
    """A module name bound by an import (numpy, torch, math or a part)."""

    def __init__(self, path):
        self.path = path


class Helper:
    """A function defined in the same file, inlined where it is called."""

    def __init__(self, node):
        self.node = node


class Unknown:
    """The value of a name whose definition failed (no further errors)."""


class Deferred:
    """A module-level name that could not be translated: fails when read."""

    def __init__(self, failure):
        self.failure = failure


class ObjectParam:
    """A parameter the schema does not declare (an environment object?)."""

    def __init__(self, node):
        self.node, self.used = node, False


class Undefined:
    """A name an `if` defines on some paths only."""

    def __init__(self, node):
        self.node = node


class Returned:
    """The value of a `return`: the total and the components (or None)."""

    def __init__(self, total, components, node):
        self.total, self.components, self.node = total, components, node


def num(value):
    base = "bool" if isinstance(value, bool) else "int" if isinstance(value, int) else "float"
    return Expr("bool" if base == "bool" else "num", [value], base, (), value)


def ref(let):
    e = let.expr
    return Expr("ref", [let], e.base, e.shape, e.const)


# ------------------------------------------------------------------ types


def broadcast(a, b, node):
    """The shape numpy gives two operands, limited to what .rv broadcasts."""
    if a == b or not b:
        return a
    if not a:
        return b
    if len(a) == 2 and len(b) == 1 and a[1] == b[0]:
        return a
    if len(a) == 1 and len(b) == 2 and b[1] == a[0]:
        return b
    raise Failure(node, "RV6010", f"shapes {shape_text(a)} and {shape_text(b)} do not combine",
                  "the reward language repeats a scalar, or a vector over the rows of a matrix")


def shape_text(shape):
    if not shape:
        return "scalar"
    return "float[" + ", ".join(str(n) for n in shape) + "]"


def parse_type(text):
    m = re.fullmatch(r"\s*(float|int|bool)\s*(?:\[\s*(\d+)\s*(?:,\s*(\d+)\s*)?\])?\s*", text)
    if not m:
        return ("float", ())
    shape = tuple(int(g) for g in m.groups()[1:] if g)
    return (m.group(1), shape)


def as_number(e):
    """A bool (or mask) in arithmetic is 1.0/0.0, as numpy computes it."""
    if e.base == "bool":
        return Expr("call", ["float", [e], None], "float", e.shape)
    return e


def as_condition(e, node):
    """Python's truth value of a scalar as a bool expression."""
    if e.shape:
        raise Failure(node, "RV6010", "the truth value of a vector is ambiguous",
                      "use any(...) or all(...) of a comparison, or where(...) for each element")
    if e.base == "bool":
        return e
    return Expr("cmp", [["!="], [e, num(0)]], "bool")


def as_bool_operand(e, node):
    if e.base != "bool":
        raise Failure(node, "RV6010", "`and`/`or` of numbers gives one of the operands in Python",
                      "compare the numbers first, e.g. `x > 0 and y > 0`")
    return e


def arith(op, a, b, node):
    a, b = as_number(a), as_number(b)
    shape = broadcast(a.shape, b.shape, node)
    base = "float" if op in ("/", "**") or "float" in (a.base, b.base) else "int"
    const = None
    if a.const is not None and b.const is not None and base == "int" and op in "+-*//":
        const = {"+": a.const + b.const, "-": a.const - b.const, "*": a.const * b.const,
                 "//": a.const // b.const if b.const else None}.get(op)
    return Expr("bin", [op, a, b], base, shape, const)


def call(name, args, base="float", shape=(), axis=None):
    return Expr("call", [name, args, axis], base, shape)


# ------------------------------------------------------------------ library table

ELEMENTWISE = {
    "exp": "exp", "expm1": "expm1", "log": "log", "log1p": "log1p", "log2": "log2", "log10": "log10",
    "sqrt": "sqrt", "sin": "sin", "cos": "cos", "tan": "tan", "sinh": "sinh", "cosh": "cosh",
    "tanh": "tanh", "floor": "floor", "ceil": "ceil", "sign": "sign", "abs": "abs", "absolute": "abs",
    "fabs": "abs", "arcsin": "asin", "asin": "asin", "arccos": "acos", "acos": "acos",
    "arctan": "atan", "atan": "atan", "sigmoid": "sigmoid", "relu": "relu", "softplus": "softplus",
    "round": "round", "around": "round", "rint": "round",
}
BINARY = {"arctan2": "atan2", "atan2": "atan2", "hypot": "hypot", "maximum": "max", "minimum": "min",
          "fmax": "max", "fmin": "min"}
REDUCTIONS = {"sum": "sum", "mean": "mean", "prod": "prod", "max": "max", "amax": "max",
              "min": "min", "amin": "min", "norm": "norm", "vector_norm": "norm"}
MASKS = {"any": "any", "all": "all", "count_nonzero": "count"}
LIBRARIES = ("numpy", "torch", "math")
BUILTINS = {"abs", "min", "max", "sum", "float", "int", "len", "round", "pow", "bool"}
ALLOWED_IMPORTS = ("numpy", "torch", "math", "typing", "__future__", "collections.abc")
# Method calls on numpy arrays and torch tensors that have a counterpart.
METHODS = set(ELEMENTWISE) | set(REDUCTIONS) | {"std", "var", "clamp", "clip", "pow", "item", "square",
                                                "dot", "any", "all", "values", "float", "double", "argmax",
                                                "argmin", "tolist", "reshape", "view", "flatten"}


class Schema:
    """One environment's variables (base variables and slices) by name."""

    def __init__(self, desc):
        self.env = desc["env"]
        self.types = {v["name"]: parse_type(v["type"]) for v in desc["variables"]}


# ------------------------------------------------------------------ the translator


class Translator:
    """Walks one function's statements, keeping what each name holds."""

    def __init__(self, source, tree, schemas):
        self.source, self.tree, self.schemas = source, tree, schemas
        self.diags = []
        self.lets = []
        self.inputs = {}       # schema name -> type, in the order first read
        self.torch = False
        self.globals = {}      # module-level names
        self.helpers = {}
        self.schema = None
        self.inline_depth = 0

    # ---------------------------------------------------------- diagnostics

    def report(self, failure):
        if failure.code is None:
            return  # a consequence of an error already reported
        node = failure.node
        line = getattr(node, "lineno", 1)
        col = getattr(node, "col_offset", 0)
        end_line = getattr(node, "end_lineno", line)
        end_col = getattr(node, "end_col_offset", col + 1)
        text = self.source.splitlines()[line - 1] if line - 1 < len(self.source.splitlines()) else ""
        column = len(text.encode()[:col].decode(errors="ignore")) + 1
        if end_line != line:
            end_column = len(text) + 1
        else:
            end_column = len(text.encode()[:end_col].decode(errors="ignore")) + 1
        self.diags.append({"line": line, "column": column, "end_column": max(end_column, column + 1),
                           "code": failure.code, "message": failure.message, "help": failure.help})

    # ---------------------------------------------------------- module level

    def translate_module(self):
        env = {}
        defs = [s for s in self.tree.body if isinstance(s, ast.FunctionDef)]
        for stmt in self.tree.body:
            try:
                self.module_statement(stmt, env)
            except Failure as f:
                self.report(f)
        named = [d for d in defs if d.name == "compute_reward"]
        function = named[0] if named else (defs[-1] if defs else None)
        if function is None:
            self.report(Failure(self.tree.body[0] if self.tree.body else self.tree, "RV6002",
                                "the file defines no reward function",
                                "define `def compute_reward(...)` returning the total and a dict of components"))
            return None
        for d in defs:
            if d is not function:
                self.helpers[d.name] = Helper(d)
        self.choose_schema(function)
        self.stored_attributes = {ast.unparse(n) for n in ast.walk(function)
                                  if isinstance(n, ast.Attribute) and isinstance(n.ctx, ast.Store)}
        returned = self.translate_function(function, env)
        if returned is None or self.diags:
            return None
        return self.render(function, returned)

    def module_statement(self, stmt, env):
        if isinstance(stmt, (ast.Import, ast.ImportFrom)):
            self.import_statement(stmt, env)
        elif isinstance(stmt, ast.FunctionDef):
            pass
        elif isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant):
            pass  # a docstring
        elif isinstance(stmt, (ast.Assign, ast.AnnAssign)):
            target = stmt.targets[0] if isinstance(stmt, ast.Assign) else stmt.target
            value = stmt.value
            if isinstance(target, ast.Tuple) and isinstance(value, ast.Tuple) and len(target.elts) == len(value.elts):
                pairs = list(zip(target.elts, value.elts))
            else:
                pairs = [(target, value)]
            for name, node in pairs:
                if not isinstance(name, ast.Name) or node is None:
                    raise Failure(stmt, "RV6009", "only constants can be defined at module level")
                env[name.id] = self.module_value(node, env)
        elif isinstance(stmt, ast.ClassDef):
            raise Failure(stmt, "RV6005", f"class `{stmt.name}` keeps state between calls",
                          "write the reward as a function of the schema's variables")
        else:
            raise Failure(stmt, "RV6009", f"a module-level {type(stmt).__name__} statement cannot be translated")

    def module_value(self, node, env):
        """A module-level constant; what cannot be one fails where it is read."""
        if isinstance(node, ast.Set) or isinstance(node, ast.List) and not node.elts:
            return Deferred(Failure(node, "RV6005", "a mutable module-level value keeps state between calls",
                                    "a reward program sees one step; it cannot keep values from earlier calls"))
        try:
            value = self.expr(node, env, mode="top", allow_dict=True)
        except Failure as f:
            return Deferred(f)
        if isinstance(value, DictVal):
            value.mutable_global = True
        return value

    def import_statement(self, stmt, env):
        for alias in stmt.names:  # until the import is known good, its names fail quietly
            env[(alias.asname or alias.name).split(".")[0]] = Unknown()
        if isinstance(stmt, ast.Import):
            for alias in stmt.names:
                self.check_import(stmt, alias.name)
                if alias.asname:
                    env[alias.asname] = Module(alias.name)
                else:
                    env[alias.name.split(".")[0]] = Module(alias.name.split(".")[0])
            return
        module = stmt.module or ""
        self.check_import(stmt, module)
        for alias in stmt.names:
            env[alias.asname or alias.name] = Module(module + "." + alias.name)

    def check_import(self, stmt, module):
        top = module.split(".")[0]
        if top == "torch":
            self.torch = True
        if not any(module == m or module.startswith(m + ".") for m in ALLOWED_IMPORTS):
            raise Failure(stmt, "RV6008", f"module `{module}` has no counterpart in the reward language",
                          "only numpy, torch and math are translated")

    def choose_schema(self, function):
        names = [a.arg for a in function.args.args]
        best = max(self.schemas, key=lambda s: sum(n in s.types for n in names))
        self.schema = best

    # ---------------------------------------------------------- the function

    def translate_function(self, function, module_env):
        env = dict(module_env)
        self.module_lets(module_env, env)
        self.globals = dict(env)
        self.bind_parameters(function, env)
        try:
            returned = self.block(function.body, env, "top")
        except Failure as f:
            self.report(f)
            return None
        if returned is None and not self.diags:
            self.report(Failure(function, "RV6011", f"`{function.name}` does not return a value on every path",
                                "end the function with `return total, components`"))
        return returned

    def module_lets(self, module_env, env):
        for name, value in module_env.items():
            if isinstance(value, Expr):
                let = Let(name, value, 0)
                self.lets.append(let)
                env[name] = ref(let)

    def bind_parameters(self, function, env):
        args = function.args
        if args.vararg or args.kwarg or args.kwonlyargs:
            node = args.vararg or args.kwarg or args.kwonlyargs[0]
            self.report(Failure(node, "RV6009", "`*args`, `**kwargs` and keyword-only parameters cannot be translated"))
        defaults = [None] * (len(args.args) - len(args.defaults)) + list(args.defaults)
        for arg, default in zip(args.args, defaults):
            try:
                env[arg.arg] = self.parameter(arg, default, env)
            except Failure as f:
                self.report(f)
                env[arg.arg] = Unknown()

    def parameter(self, arg, default, env):
        if arg.arg in self.schema.types:
            base, shape = self.schema.types[arg.arg]
            return Expr("ref", [arg.arg], base, shape)
        if default is None:
            return ObjectParam(arg)
        if isinstance(default, (ast.List, ast.Dict, ast.Set, ast.Call)):
            raise Failure(default, "RV6005", f"the mutable default of `{arg.arg}` keeps state between calls",
                          "Python creates the default once, so changes to it carry over to the next call")
        value = self.expr(default, env, "top")
        let = Let(arg.arg, value, default.lineno)
        self.lets.append(let)
        return ref(let)

    def unknown_parameter(self, arg):
        close = difflib.get_close_matches(arg.arg, list(self.schema.types), n=3, cutoff=0.5)
        help_text = ("close names: " + ", ".join(f"`{c}`" for c in close)) if close else \
            "the schema declares: " + ", ".join(f"`{c}`" for c in list(self.schema.types)[:12])
        self.report(Failure(arg, "RV6003", f"parameter `{arg.arg}` is not a variable of `{self.schema.env}`",
                            help_text))

    # ---------------------------------------------------------- statements

    def block(self, stmts, env, mode):
        """Runs statements; returns a Returned when the block returns."""
        for i, stmt in enumerate(stmts):
            if isinstance(stmt, ast.Return):
                return self.return_statement(stmt, env, mode)
            if isinstance(stmt, ast.If) and contains_return(stmt):
                return self.if_returning(stmt, stmts[i + 1:], env, mode)
            try:
                try:
                    self.statement(stmt, env, mode)
                except (AttributeError, TypeError, ValueError, KeyError, IndexError) as e:
                    raise Failure(stmt, "RV6009", f"this statement cannot be translated ({type(e).__name__})")
            except Failure as f:
                if self.inline_depth:
                    raise
                self.report(f)
                for name in assigned_names(stmt):
                    env[name] = Unknown()
        return None

    def statement(self, stmt, env, mode):
        if isinstance(stmt, ast.Assign):
            for target in stmt.targets:
                if isinstance(target, ast.Attribute):
                    self.assign(target, None, stmt.value, env, mode)  # fails: state kept on an object
            value = self.expr(stmt.value, env, mode, allow_dict=True)
            for target in stmt.targets:
                self.assign(target, value, stmt.value, env, mode)
        elif isinstance(stmt, ast.AnnAssign) and stmt.value is not None:
            self.assign(stmt.target, self.expr(stmt.value, env, mode, allow_dict=True), stmt.value, env, mode)
        elif isinstance(stmt, ast.AugAssign):
            self.aug_assign(stmt, env, mode)
        elif isinstance(stmt, ast.If):
            self.if_statement(stmt, env, mode)
        elif isinstance(stmt, ast.For):
            self.for_statement(stmt, env, mode)
        elif isinstance(stmt, ast.While):
            raise Failure(stmt, "RV6004", "a `while` loop cannot be translated",
                          "the reward language has no loops; write the computation with vector operations")
        elif isinstance(stmt, (ast.Global, ast.Nonlocal)):
            raise Failure(stmt, "RV6005", f"`{type(stmt).__name__.lower()}` keeps state between calls",
                          "a reward program sees one step; pass what it needs as a schema variable")
        elif isinstance(stmt, (ast.Import, ast.ImportFrom)):
            self.import_statement(stmt, env)
        elif isinstance(stmt, (ast.Pass, ast.Assert)) or is_docstring(stmt):
            pass
        elif isinstance(stmt, ast.Expr):
            self.expression_statement(stmt, env, mode)
        else:
            raise Failure(stmt, "RV6009", f"a `{type(stmt).__name__}` statement cannot be translated")

    def expression_statement(self, stmt, env, mode):
        node = stmt.value
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "print":
            raise Failure(node, "RV6009", "`print` writes output, which a reward program cannot",
                          "remove the call; `revolvec eval` shows every component")
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr in ("append", "update", "extend"):
            raise Failure(node, "RV6005", f"`.{node.func.attr}` changes a value in place",
                          "values are never changed in place in the reward language; compute a new one")
        self.expr(node, env, mode)

    def assign(self, target, value, value_node, env, mode):
        if isinstance(target, ast.Name):
            self.bind(target.id, value, value_node, env, mode)
        elif isinstance(target, (ast.Tuple, ast.List)):
            self.unpack(target, value, value_node, env, mode)
        elif isinstance(target, ast.Subscript):
            self.store_item(target, value, value_node, env, mode)
        elif isinstance(target, ast.Attribute):
            owner = root_name(target)
            raise Failure(target, "RV6005", f"assigning `{ast.unparse(target)}` keeps state between calls",
                          f"`{owner}.` attributes outlive the call; a reward program sees one step")
        else:
            raise Failure(target, "RV6009", "this assignment target cannot be translated")

    def bind(self, name, value, value_node, env, mode):
        if isinstance(value, Expr) and mode == "top" and value.kind != "ref":
            let = Let(name, value, value_node.lineno)
            self.lets.append(let)
            value = ref(let)
        env[name] = value

    def unpack(self, target, value, value_node, env, mode):
        if isinstance(value_node, (ast.Tuple, ast.List)) and len(value_node.elts) == len(target.elts):
            values = [self.expr(v, env, mode) for v in value_node.elts]
            for t, v, n in zip(target.elts, values, value_node.elts):
                self.assign(t, v, n, env, mode)
            return
        if isinstance(value, Expr) and len(value.shape) == 1 and value.shape[0] == len(target.elts):
            for k, t in enumerate(target.elts):
                self.assign(t, index_expr(value, [k], (), "float"), value_node, env, mode)
            return
        raise Failure(target, "RV6010", "the value does not unpack into these names")

    def store_item(self, target, value, value_node, env, mode):
        owner = self.expr(target.value, env, mode, allow_dict=True)
        if not isinstance(owner, DictVal):
            raise Failure(target, "RV6009", "assigning an element of a vector cannot be translated",
                          "use with_element(v, i, x), a copy of v with element i replaced")
        if owner.mutable_global:
            raise Failure(target, "RV6005", "changing a module-level dictionary keeps state between calls")
        key = self.key(target.slice, env)
        if not isinstance(value, Expr):
            raise Failure(value_node, "RV6010", "a component must be a number")
        if mode == "top" and value.kind != "ref":
            let = Let(key, value, value_node.lineno)
            self.lets.append(let)
            value = ref(let)
        owner.items[key] = value

    def key(self, node, env):
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            return node.value
        if isinstance(node, ast.Name) and isinstance(env.get(node.id), str):
            return env[node.id]
        raise Failure(node, "RV6010", "a dictionary key must be a string constant")

    def aug_assign(self, stmt, env, mode):
        if isinstance(stmt.target, ast.Attribute):
            self.assign(stmt.target, None, stmt, env, mode)
        load = copy_as_load(stmt.target)
        value = self.binop(stmt.op, self.expr(load, env, mode), self.expr(stmt.value, env, mode), stmt)
        self.assign(stmt.target, value, stmt, env, mode)

    # ---------------------------------------------------------- conditionals

    def if_statement(self, stmt, env, mode):
        cond = as_condition(self.expr(stmt.test, env, mode), stmt.test)
        then_env, else_env = dict(env), dict(env)
        copy_dicts(then_env)
        copy_dicts(else_env)
        self.block(stmt.body, then_env, "branch")
        self.block(stmt.orelse, else_env, "branch")
        self.merge(cond, then_env, else_env, env, mode, stmt)

    def merge(self, cond, then_env, else_env, env, mode, stmt):
        for name in list(dict.fromkeys(list(then_env) + list(else_env))):
            a, b = then_env.get(name), else_env.get(name)
            if isinstance(a, DictVal) and isinstance(b, DictVal):
                env[name] = self.merge_dicts(cond, a, b, mode, stmt)
            elif a is b:
                continue
            elif isinstance(a, Expr) and isinstance(b, Expr):
                self.bind(name, choose(cond, a, b, stmt), stmt, env, mode)
            elif isinstance(a, (Unknown,)) or isinstance(b, Unknown):
                env[name] = Unknown()
            else:
                env[name] = Undefined(stmt)

    def merge_dicts(self, cond, a, b, mode, stmt):
        out = DictVal({}, a.mutable_global)
        for key in dict.fromkeys(list(a.items) + list(b.items)):
            x, y = a.items.get(key), b.items.get(key)
            if x is None or y is None:
                raise Failure(stmt, "RV6011", f"component `{key}` is set on one branch only",
                              "give the key a value before the `if` so every step logs it")
            value = x if x is y else choose(cond, x, y, stmt)
            if value is not x and mode == "top":
                let = Let(key, value, stmt.lineno)
                self.lets.append(let)
                value = ref(let)
            out.items[key] = value
        return out

    def if_returning(self, stmt, rest, env, mode):
        cond = as_condition(self.expr(stmt.test, env, mode), stmt.test)
        then_env, else_env = dict(env), dict(env)
        copy_dicts(then_env)
        copy_dicts(else_env)
        a = self.block(stmt.body + rest, then_env, "branch")
        b = self.block(stmt.orelse + rest, else_env, "branch")
        if a is None or b is None:
            raise Failure(stmt, "RV6011", "the function does not return on every path",
                          "end the function with `return total, components`")
        return self.merge_returns(cond, a, b, stmt)

    def merge_returns(self, cond, a, b, stmt):
        total = choose(cond, a.total, b.total, stmt)
        if (a.components is None) != (b.components is None) or \
                a.components is not None and list(a.components) != list(b.components):
            raise Failure(b.node, "RV6011", "the returns give different components",
                          f"the return at line {a.node.lineno} and this one must return the same keys")
        comps = None
        if a.components is not None:
            comps = {k: a.components[k] if a.components[k] is b.components[k]
                     else choose(cond, a.components[k], b.components[k], stmt) for k in a.components}
        return Returned(total, comps, a.node)

    # ---------------------------------------------------------- loops

    def for_statement(self, stmt, env, mode):
        if stmt.orelse:
            raise Failure(stmt, "RV6009", "`for ... else` cannot be translated")
        for node in ast.walk(stmt):
            if isinstance(node, (ast.Break, ast.Continue, ast.Return)):
                raise Failure(node, "RV6004", f"`{type(node).__name__.lower()}` inside a loop cannot be translated")
        values = self.loop_values(stmt, env, mode)
        if len(values) > 256:
            raise Failure(stmt.iter, "RV6004", "a loop of more than 256 iterations is not unrolled")
        for value in values:
            if isinstance(stmt.target, ast.Tuple) and isinstance(value, tuple):
                for t, v in zip(stmt.target.elts, value):
                    env[t.id] = v
            elif isinstance(stmt.target, ast.Name):
                env[stmt.target.id] = value
            else:
                raise Failure(stmt.target, "RV6009", "this loop target cannot be translated")
            self.block(stmt.body, env, mode)

    def loop_values(self, stmt, env, mode):
        it = stmt.iter
        if isinstance(it, ast.Call) and isinstance(it.func, ast.Name) and it.func.id == "range":
            bounds = [self.constant_int(a, env, mode) for a in it.args]
            return [num(i) for i in range(*bounds)]
        if isinstance(it, ast.Call) and isinstance(it.func, ast.Attribute) and it.func.attr in ("items", "keys", "values"):
            d = self.expr(it.func.value, env, mode, allow_dict=True)
            if isinstance(d, DictVal):
                pick = {"items": lambda k, v: (k, v), "keys": lambda k, v: k, "values": lambda k, v: v}[it.func.attr]
                return [pick(k, v) for k, v in d.items.items()]
        if isinstance(it, ast.Name) and isinstance(env.get(it.id), DictVal):
            return list(env[it.id].items)
        raise Failure(it, "RV6004", f"a loop over `{ast.unparse(it)}` cannot be translated",
                      "only `for i in range(N)` with a constant N and loops over a dict's items are unrolled; "
                      "write the computation with vector operations (sum, norm, where, ...)")

    def constant_int(self, node, env, mode):
        e = self.expr(node, env, mode)
        if not isinstance(e, Expr) or not isinstance(e.const, int) or isinstance(e.const, bool):
            raise Failure(node, "RV6010", f"`{ast.unparse(node)}` is not an integer known before the step",
                          "indices, slice bounds and loop counts must be constants")
        return e.const

    # ---------------------------------------------------------- returns

    def return_statement(self, stmt, env, mode):
        node = stmt.value
        if node is None:
            raise Failure(stmt, "RV6011", "`return` without a value")
        if isinstance(node, ast.Tuple) and len(node.elts) == 2:
            total = self.expr(node.elts[0], env, mode)
            comps = self.expr(node.elts[1], env, mode, allow_dict=True)
            if not isinstance(comps, DictVal):
                raise Failure(node.elts[1], "RV6011", "the second returned value is not a dictionary of components")
            comps = dict(comps.items)
        elif isinstance(node, ast.Tuple):
            raise Failure(node, "RV6011", f"a return of {len(node.elts)} values",
                          "return the total, or the total and a dictionary of components")
        else:
            total, comps = self.expr(node, env, mode), None
        if not isinstance(total, Expr) or total.shape:
            raise Failure(node, "RV6011", "the total is not a number")
        return Returned(total, comps, stmt)

    # ---------------------------------------------------------- expressions

    def expr(self, node, env, mode, allow_dict=False):
        value = self.expr_any(node, env, mode)
        if isinstance(value, DictVal) and not allow_dict:
            raise Failure(node, "RV6010", "a dictionary is not a number")
        if isinstance(value, Module):
            raise Failure(node, "RV6010", f"module `{value.path}` used as a value")
        if isinstance(value, str) and not allow_dict:
            raise Failure(node, "RV6010", "a string is not a number",
                          "the reward language has no strings; strings may only be dictionary keys")
        if isinstance(value, tuple):
            raise Failure(node, "RV6009", f"`{ast.unparse(node)}` cannot be translated")
        return value

    def expr_any(self, node, env, mode):
        method = getattr(self, "x_" + type(node).__name__, None)
        if method is None:
            raise Failure(node, "RV6009", f"{describe(node)} cannot be translated")
        return method(node, env, mode)

    def x_Constant(self, node, env, mode):
        if isinstance(node.value, (bool, int, float)) and not isinstance(node.value, complex):
            if isinstance(node.value, int) and not isinstance(node.value, bool) and abs(node.value) >= 2 ** 63:
                raise Failure(node, "RV6010", "an integer beyond 64 bits")
            return num(node.value)
        if isinstance(node.value, str) or node.value is None:
            return node.value
        raise Failure(node, "RV6009", f"the constant `{ast.unparse(node)}` cannot be translated")

    def x_Name(self, node, env, mode):
        if node.id not in env:
            if node.id in ("True", "False"):
                return num(node.id == "True")
            if node.id in BUILTINS:
                return Module(node.id)
            raise Failure(node, "RV6012", f"`{node.id}` is not defined here",
                          "only the function's parameters, its local names and module-level constants are known")
        value = env[node.id]
        if isinstance(value, ObjectParam):
            if not value.used:
                value.used = True
                self.unknown_parameter(value.node)
            raise Failure(node, None, "")
        if isinstance(value, Deferred):
            raise value.failure
        if isinstance(value, Undefined):
            raise Failure(node, "RV6012", f"`{node.id}` is defined on some paths only",
                          f"the `if` at line {value.node.lineno} leaves it undefined on one branch; give it a value on each")
        if isinstance(value, Unknown):
            raise Failure(node, None, "")
        return value

    def x_UnaryOp(self, node, env, mode):
        e = self.expr(node.operand, env, mode)
        if isinstance(node.op, ast.Not):
            return Expr("not", [as_condition(e, node.operand)], "bool")
        if isinstance(node.op, ast.Invert):
            if e.base != "bool":
                raise Failure(node, "RV6009", "`~` of an integer cannot be translated")
            return Expr("not", [e], "bool", e.shape)
        e = as_number(e)
        sign = "-" if isinstance(node.op, ast.USub) else "+"
        const = None if e.const is None else (-e.const if sign == "-" else e.const)
        return Expr("unary", [sign, e], e.base, e.shape, const)

    def x_BinOp(self, node, env, mode):
        return self.binop(node.op, self.expr(node.left, env, mode), self.expr(node.right, env, mode), node)

    def binop(self, op, a, b, node):
        symbols = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.FloorDiv: "//",
                   ast.Mod: "%", ast.Pow: "**"}
        if isinstance(op, (ast.BitAnd, ast.BitOr)) and a.base == "bool" and b.base == "bool":
            word = "and" if isinstance(op, ast.BitAnd) else "or"
            return Expr("boolop", [word, [a, b]], "bool", broadcast(a.shape, b.shape, node))
        if isinstance(op, ast.MatMult):
            return self.matmul(a, b, node)
        if type(op) not in symbols:
            raise Failure(node, "RV6009", f"the operator `{ast.unparse(node)}` cannot be translated")
        return arith(symbols[type(op)], a, b, node)

    def matmul(self, a, b, node):
        if len(a.shape) == 1 and a.shape == b.shape:
            return call("dot", [a, b])
        if len(a.shape) == 2 and len(b.shape) == 1 and a.shape[1] == b.shape[0]:
            return call("sum", [arith("*", a, b, node)], shape=(a.shape[0],), axis=1)
        raise Failure(node, "RV6010", f"`@` of {shape_text(a.shape)} and {shape_text(b.shape)} cannot be translated",
                      "the reward language writes a matrix-vector product as sum(M * v, axis=1)")

    def x_BoolOp(self, node, env, mode):
        values = [as_bool_operand(self.expr(v, env, mode), v) for v in node.values]
        shape = ()
        for v in values:
            shape = broadcast(shape, v.shape, node)
        return Expr("boolop", ["and" if isinstance(node.op, ast.And) else "or", values], "bool", shape)

    def x_Compare(self, node, env, mode):
        symbols = {ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">=", ast.Eq: "==", ast.NotEq: "!="}
        operands = [self.expr(node.left, env, mode)] + [self.expr(c, env, mode) for c in node.comparators]
        ops = []
        for op in node.ops:
            if type(op) not in symbols:
                raise Failure(node, "RV6009", f"the comparison `{ast.unparse(node)}` cannot be translated")
            ops.append(symbols[type(op)])
        shape = ()
        for k, e in enumerate(operands):
            if e.base == "bool" and ops[min(k, len(ops) - 1)] not in ("==", "!="):
                operands[k] = as_number(e)
            shape = broadcast(shape, e.shape, node)
        return Expr("cmp", [ops, operands], "bool", shape)

    def x_IfExp(self, node, env, mode):
        cond = as_condition(self.expr(node.test, env, mode), node.test)
        return choose(cond, self.expr(node.body, env, mode), self.expr(node.orelse, env, mode), node)

    def x_Attribute(self, node, env, mode):
        base = node.value
        if isinstance(base, ast.Name) and isinstance(env.get(base.id, None), Module) or \
                isinstance(base, ast.Attribute) and self.module_path(base, env):
            path = self.module_path(node, env)
            if path in ("math.pi", "numpy.pi", "torch.pi"):
                return Expr("num", [3.141592653589793], "float", (), 3.141592653589793)
            if path in ("math.e", "numpy.e"):
                return Expr("num", [2.718281828459045], "float", (), 2.718281828459045)
            if path in ("math.inf", "numpy.inf"):
                return arith("/", num(1.0), num(0.0), node)
            return Module(path)
        return self.object_attribute(node, env, mode)

    def object_attribute(self, node, env, mode):
        owner = root_name(node)
        value = env.get(owner) if owner else None
        if ast.unparse(node) in self.stored_attributes:
            raise Failure(node, "RV6005", f"`{ast.unparse(node)}` is kept between calls",
                          "the function assigns it, so it carries a value from one step to the next; "
                          "a reward program sees one step")
        if owner is None or isinstance(value, ObjectParam) or owner == "self" or value is None:
            raise Failure(node, "RV6006", f"`{ast.unparse(node)}` reads an attribute of an object",
                          "a reward program reads only schema variables; add the quantity to the schema "
                          "and take it as a parameter")
        base = self.expr(node.value, env, mode)
        if node.attr == "shape":
            return ("shape", base)
        if node.attr == "T" and len(base.shape) == 2:
            raise Failure(node, "RV6009", "a transposed matrix cannot be translated")
        raise Failure(node, "RV6006", f"`{ast.unparse(node)}` reads attribute `{node.attr}` of a value")

    def module_path(self, node, env):
        if isinstance(node, ast.Name):
            value = env.get(node.id)
            return value.path if isinstance(value, Module) else None
        if isinstance(node, ast.Attribute):
            head = self.module_path(node.value, env)
            return head + "." + node.attr if head else None
        return None

    def x_Subscript(self, node, env, mode):
        owner = self.expr_any(node.value, env, mode)
        if isinstance(owner, tuple) and owner[0] == "shape":
            k = self.constant_int(node.slice, env, mode)
            return num(owner[1].shape[k])
        if isinstance(owner, DictVal):
            key = self.key(node.slice, env)
            if key not in owner.items:
                raise Failure(node, "RV6012", f"the dictionary has no key `{key}` here")
            return owner.items[key]
        if isinstance(owner, Module) or not isinstance(owner, Expr):
            raise Failure(node, "RV6009", f"`{ast.unparse(node)}` cannot be translated")
        parts = list(node.slice.elts) if isinstance(node.slice, ast.Tuple) else [node.slice]
        if len(parts) != len(owner.shape):
            raise Failure(node, "RV6010", f"{len(parts)} subscripts of a {shape_text(owner.shape)} value",
                          "a reward program sees one environment, not a batch: `x[:, i]` of training code is `x[i]`")
        subs, shape = [], []
        for part, n in zip(parts, owner.shape):
            sub, length = self.subscript(part, n, env, mode)
            subs.append(sub)
            if length is not None:
                shape.append(length)
        return index_expr(owner, subs, tuple(shape), owner.base)

    def subscript(self, part, n, env, mode):
        if isinstance(part, ast.Slice):
            lo = 0 if part.lower is None else self.constant_int(part.lower, env, mode)
            hi = n if part.upper is None else self.constant_int(part.upper, env, mode)
            step = 1 if part.step is None else self.constant_int(part.step, env, mode)
            if step <= 0:
                raise Failure(part, "RV6010", "a slice with a step below 1 cannot be translated")
            length = len(range(n)[lo:hi:step])
            if length == 0:
                raise Failure(part, "RV6010", "an empty slice")
            return (slice(lo if part.lower is not None else None, hi if part.upper is not None else None,
                          step if part.step is not None else None), length)
        k = self.constant_int(part, env, mode)
        if not -n <= k < n:
            raise Failure(part, "RV6010", f"index {k} is outside a vector of {n} elements")
        return (k, None)

    def x_List(self, node, env, mode):
        return self.vector([self.expr(e, env, mode) for e in node.elts], node)

    x_Tuple = x_List

    def vector(self, elements, node):
        if not elements:
            raise Failure(node, "RV6010", "an empty list")
        shapes = {e.shape for e in elements}
        if len(shapes) != 1 or len(next(iter(shapes))) > 1:
            raise Failure(node, "RV6010", "a list of values of different shapes")
        inner = next(iter(shapes))
        base = "bool" if all(e.base == "bool" for e in elements) else "float"
        if base == "float":
            elements = [as_number(e) for e in elements]
        return Expr("vec", elements, base, (len(elements),) + inner)

    def x_Dict(self, node, env, mode):
        items = {}
        for k, v in zip(node.keys, node.values):
            if k is None:
                raise Failure(node, "RV6009", "`**` in a dictionary cannot be translated")
            items[self.key(k, env)] = self.expr(v, env, mode)
        return DictVal(items)

    def x_Call(self, node, env, mode):
        return CallTranslator(self, node, env, mode).translate()

    def inline(self, helper, node, args, env):
        """A helper of the same file, run on the call's arguments."""
        params = helper.node.args.args
        if len(args) != len(params) or self.inline_depth > 8:
            raise Failure(node, "RV6007", f"the call of helper `{helper.node.name}` cannot be inlined")
        if node.keywords:
            raise Failure(node, "RV6007", f"keyword arguments of helper `{helper.node.name}` cannot be inlined")
        local = dict(self.globals)
        for p, a in zip(params, args):
            local[p.arg] = a
        self.inline_depth += 1
        try:
            returned = self.block(helper.node.body, local, "branch")
        finally:
            self.inline_depth -= 1
        if returned is None:
            raise Failure(node, "RV6011", f"helper `{helper.node.name}` does not return a value on every path")
        return returned.total

    # ---------------------------------------------------------- rendering

    def render(self, function, returned):
        return Renderer(self, function, returned).text()


# ------------------------------------------------------------------ calls


class CallTranslator:
    """One call: a library function, a method of a value, a builtin or a helper."""

    def __init__(self, t, node, env, mode):
        self.t, self.node, self.env, self.mode = t, node, env, mode
        self.is_method = False

    def translate(self):
        func = self.node.func
        if isinstance(func, ast.Name) and isinstance(self.env.get(func.id), (Unknown, Deferred, Undefined)):
            self.t.expr(func, self.env, self.mode)  # raises that name's failure
        if isinstance(func, ast.Name) and isinstance(self.env.get(func.id), Helper):
            args = [self.t.expr(a, self.env, self.mode) for a in self.node.args]
            return self.t.inline(self.env[func.id], self.node, args, self.env)
        path = self.t.module_path(func, self.env) if isinstance(func, (ast.Name, ast.Attribute)) else None
        if isinstance(func, ast.Name) and func.id not in self.env:
            if func.id in self.t.helpers:
                args = [self.t.expr(a, self.env, self.mode) for a in self.node.args]
                return self.t.inline(self.t.helpers[func.id], self.node, args, self.env)
            if func.id in BUILTINS:
                return self.library("builtin", func.id)
            raise Failure(func, "RV6007", f"`{func.id}` is not a known function",
                          "only numpy, torch and math functions and helpers defined in the same file are translated")
        if path:
            family = next((m for m in LIBRARIES if path == m or path.startswith(m + ".")), None)
            if family:
                return self.library(family, path.rsplit(".", 1)[-1], path)
        if isinstance(func, ast.Attribute):
            return self.method(func)
        raise Failure(func, "RV6007", f"`{ast.unparse(func)}` is not a known function")

    def args(self):
        return [self.t.expr(a, self.env, self.mode) for a in self.node.args]

    def keywords(self):
        out = {}
        for k in self.node.keywords:
            if k.arg is None:
                raise Failure(k, "RV6009", "`**kwargs` in a call cannot be translated")
            out[k.arg] = k.value
        return out

    def fail(self, what=None, help_text=""):
        name = what or ast.unparse(self.node.func)
        raise Failure(self.node, "RV6007", f"`{name}` has no counterpart in the reward language", help_text)

    def library(self, family, name, path=None):
        path = path or name
        args, kw = self.args(), self.keywords()
        if family == "builtin":
            return self.builtin(name, args, kw)
        if family == "torch" and name == "tensor" or name in ("array", "asarray", "as_tensor", "float64"):
            return self.array(args)
        return self.function(name, args, kw, family, path)

    def builtin(self, name, args, kw):
        if name == "abs" and len(args) == 1:
            a = as_number(args[0])
            return call("abs", [a], a.base, a.shape)
        if name in ("min", "max"):
            if len(args) == 1 and args[0].shape:
                return call(name, [as_number(args[0])])
            return self.pairwise(name, args)
        if name == "sum" and len(args) == 1:
            return self.python_sum(args[0])
        if name == "float" and len(args) == 1:
            return as_float(args[0])
        if name == "int" and len(args) == 1 and not args[0].shape:
            return call("int", [args[0]], "int")
        if name == "bool" and len(args) == 1:
            return as_condition(args[0], self.node)
        if name == "len" and len(args) == 1 and args[0].shape:
            return num(args[0].shape[0])
        if name == "round" and len(args) == 1:
            return call("round", [as_number(args[0])], "float", args[0].shape)
        if name == "pow" and len(args) == 2:
            return arith("**", args[0], args[1], self.node)
        self.fail(name)

    def pairwise(self, name, args):
        if len(args) < 2:
            self.fail(name)
        out = as_number(args[0])
        for a in args[1:]:
            a = as_number(a)
            out = call(name, [out, a], "float" if "float" in (out.base, a.base) else "int",
                       broadcast(out.shape, a.shape, self.node))
        return out

    def python_sum(self, value):
        if isinstance(value, Expr) and value.kind == "vec":
            out = num(0)
            for e in value.args:
                out = arith("+", out, e, self.node)
            return out
        if isinstance(value, Expr) and len(value.shape) == 1:
            return call("sum", [as_number(value)])
        self.fail("sum")

    def array(self, args):
        if len(args) != 1:
            self.fail()
        return as_float(args[0]) if args[0].base != "float" else args[0]

    def function(self, name, args, kw, family, path):
        if name in ELEMENTWISE and len(args) == 1:
            return self.elementwise(ELEMENTWISE[name], args[0], kw)
        if name in BINARY and len(args) == 2:
            return self.pairwise(BINARY[name], args) if BINARY[name] in ("min", "max") else \
                call(BINARY[name], [as_number(a) for a in args], "float", broadcast(args[0].shape, args[1].shape, self.node))
        if name == "square" and len(args) == 1:
            return arith("**", args[0], num(2), self.node)
        if name in ("power", "pow") and len(args) == 2:
            return arith("**", args[0], args[1], self.node)
        if name in ("clip", "clamp"):
            return self.clip(args, kw)
        if name in ("max", "min") and family == "torch" and len(args) == 2:
            return self.pairwise(name, args)
        if name in REDUCTIONS or name in ("std", "var"):
            return self.reduction(name, args, kw, family)
        if name in MASKS and len(args) == 1:
            return self.mask_reduction(MASKS[name], args[0])
        if name in ("dot", "inner") and len(args) == 2 and args[0].shape == args[1].shape and len(args[0].shape) == 1:
            return call("dot", [as_number(a) for a in args])
        if name == "cross" and len(args) == 2 and args[0].shape == args[1].shape == (3,):
            return call("cross", args, "float", (3,))
        if name == "where" and len(args) == 3:
            return self.where(args)
        if name in ("argmax", "argmin") and len(args) == 1 and len(args[0].shape) == 1:
            return call(name, [as_number(args[0])], "int")
        if name == "normalize" and path.startswith("torch.nn.functional") and len(args) == 1 and len(args[0].shape) == 1:
            return call("normalize", args, "float", args[0].shape)
        if name in ("zeros_like", "ones_like") and len(args) == 1 and len(args[0].shape) <= 1:
            value = num(0.0 if name == "zeros_like" else 1.0)
            return value if not args[0].shape else Expr("vec", [value] * args[0].shape[0], "float", args[0].shape)
        if name in ("reshape", "view"):
            return self.reshape(args, path)
        if name == "flatten" and len(args) == 1 and len(args[0].shape) == 2:
            return call("flatten", args, args[0].base, (args[0].shape[0] * args[0].shape[1],))
        if name == "diff" and len(args) == 1 and len(args[0].shape) == 1 and args[0].shape[0] > 1 and not kw:
            v, n = as_number(args[0]), args[0].shape[0]
            later = index_expr(v, [slice(1, None, None)], (n - 1,), v.base)
            earlier = index_expr(v, [slice(None, -1, None)], (n - 1,), v.base)
            return arith("-", later, earlier, self.node)
        self.fail(path, "see docs/python_import.md for the functions that are translated")

    def reshape(self, args, path):
        """v.reshape(n, m), np.reshape(v, (n, m)); -1 stands for the rest."""
        nodes = self.node.args if self.is_method else self.node.args[1:]
        if len(nodes) == 1 and isinstance(nodes[0], (ast.Tuple, ast.List)):
            nodes = nodes[0].elts
        dims = [self.t.constant_int(n, self.env, self.mode) for n in nodes]
        v = args[0]
        size = math.prod(v.shape)
        if dims.count(-1) == 1:
            rest = math.prod(d for d in dims if d != -1)
            dims[dims.index(-1)] = size // rest if rest and size % rest == 0 else 0
        if math.prod(dims) != size or not 1 <= len(dims) <= 2:
            raise Failure(self.node, "RV6010", f"a {shape_text(v.shape)} value cannot be reshaped to {tuple(dims)}")
        if len(dims) == 1:
            return v if len(v.shape) == 1 else call("flatten", [v], v.base, (size,))
        if len(v.shape) == 2:
            v = call("flatten", [v], v.base, (size,))
        return call("reshape", [v, num(dims[0]), num(dims[1])], v.base, tuple(dims))

    def elementwise(self, name, a, kw):
        if kw:
            raise Failure(self.node, "RV6009", f"keyword arguments of `{name}` cannot be translated")
        a = as_number(a)
        base = a.base if name in ("abs", "sign", "relu") else "float"
        return call(name, [a], base, a.shape)

    def clip(self, args, kw):
        x = as_number(args[0])
        lo = args[1] if len(args) > 1 else (self.t.expr(kw["min"], self.env, self.mode) if "min" in kw else None)
        hi = args[2] if len(args) > 2 else (self.t.expr(kw["max"], self.env, self.mode) if "max" in kw else None)
        for k in ("a_min", "a_max"):
            if k in kw:
                value = self.t.expr(kw[k], self.env, self.mode)
                lo, hi = (value, hi) if k == "a_min" else (lo, value)
        if lo is not None and hi is not None:
            if not isinstance(lo, Expr) or not isinstance(hi, Expr):
                return self.one_sided(x, lo, hi)  # np.clip(x, lo, None)
            shape = broadcast(broadcast(x.shape, lo.shape, self.node), hi.shape, self.node)
            return call("clip", [x, as_number(lo), as_number(hi)], "float" if "float" in (x.base, lo.base, hi.base) else "int", shape)
        return self.one_sided(x, lo, hi)

    def one_sided(self, x, lo, hi):
        if isinstance(lo, Expr):
            return self.pairwise("max", [x, lo])
        if isinstance(hi, Expr):
            return self.pairwise("min", [x, hi])
        self.fail("clip")

    def reduction(self, name, args, kw, family):
        if not args or not isinstance(args[0], Expr):
            self.fail(name)
        v = as_number(args[0])
        axis = self.axis(kw, v)
        if name in ("max", "min") and family == "torch" and ("dim" in kw or "axis" in kw):
            self.fail(name, "torch.max with `dim=` gives values and indices; use amax(x, dim=...)")
        extra = set(kw) - {"axis", "dim", "ddof", "unbiased", "correction", "ord", "p"}
        if extra or len(args) > 1 and name not in ("norm",):
            self.fail(name, "only the value and `axis=`/`dim=` are translated")
        if not v.shape:
            if name in ("sum", "mean", "prod", "max", "min"):
                return v
            if name == "norm":
                return call("abs", [v])
            self.fail(name)
        if name == "norm":
            return self.norm(v, args, kw, axis)
        if name in ("std", "var"):
            return self.spread(name, v, kw, family, axis)
        shape = reduced_shape(v.shape, axis)
        return call(REDUCTIONS[name], [v], "float", shape, axis)

    def axis(self, kw, v):
        node = kw.get("axis") or kw.get("dim")
        if node is None:
            return None
        k = self.t.constant_int(node, self.env, self.mode)
        if len(v.shape) == 1 and k in (0, -1):
            return None
        if len(v.shape) == 2 and k in (0, 1, -1, -2):
            return k % 2
        raise Failure(node, "RV6010", f"axis {k} of a {shape_text(v.shape)} value")

    def norm(self, v, args, kw, axis):
        positional = self.node.args if self.is_method else self.node.args[1:]
        order_node = kw.get("ord") or kw.get("p") or (positional[0] if positional else None)
        order = 2 if order_node is None else ast.literal_eval(order_node) if not isinstance(order_node, ast.Attribute) else "inf"
        shape = reduced_shape(v.shape, axis)
        if order == 2 or order == 2.0:
            return call("norm", [v], "float", shape, axis)
        if order == 1 or order == 1.0:
            return call("sum", [call("abs", [v], "float", v.shape)], "float", shape, axis)
        if order in ("inf", float("inf")):
            return call("max", [call("abs", [v], "float", v.shape)], "float", shape, axis)
        raise Failure(order_node, "RV6007", f"a norm of order {order} has no counterpart")

    def spread(self, name, v, kw, family, axis):
        ddof = 0
        if family == "torch":
            ddof = 1
            if "unbiased" in kw:
                ddof = int(bool(ast.literal_eval(kw["unbiased"])))
            if "correction" in kw:
                ddof = int(ast.literal_eval(kw["correction"]))
        elif "ddof" in kw:
            ddof = int(ast.literal_eval(kw["ddof"]))
        shape = reduced_shape(v.shape, axis)
        if ddof == 0:
            return call(name, [v], "float", shape, axis)
        if axis is not None:
            self.fail(name, "the sample variance along an axis is not translated")
        n = v.shape[0] if len(v.shape) == 1 else v.shape[0] * v.shape[1]
        dev = arith("**", arith("-", v, call("mean", [v]), self.node), num(2), self.node)
        variance = arith("/", call("sum", [dev]), num(n - ddof), self.node)
        return variance if name == "var" else call("sqrt", [variance])

    def mask_reduction(self, name, m):
        if m.base != "bool" or not m.shape:
            m = Expr("cmp", [["!="], [m, num(0)]], "bool", m.shape)
        return call(name, [m], "int" if name == "count" else "bool")

    def where(self, args):
        cond, a, b = args
        if cond.base != "bool":
            cond = Expr("cmp", [["!="], [cond, num(0)]], "bool", cond.shape)
        if not cond.shape and not a.shape and not b.shape:
            return choose(cond, as_number(a), as_number(b), self.node)
        shape = broadcast(broadcast(cond.shape, a.shape, self.node), b.shape, self.node)
        return call("where", [cond, as_number(a), as_number(b)], "float", shape)

    def method(self, func):
        owner = root_name(func)
        value = self.env.get(owner) if owner else None
        if isinstance(value, (Unknown, Deferred, Undefined)):
            self.t.expr(ast.Name(id=owner, ctx=ast.Load(), lineno=func.lineno, col_offset=func.col_offset,
                                 end_lineno=func.lineno, end_col_offset=func.col_offset + len(owner)),
                        self.env, self.mode)
        computed = owner is None or isinstance(value, (Expr, DictVal, Module))  # `(x > 0).float()`, `np.abs(x).sum()`
        if not computed or owner == "self":
            raise Failure(func, "RV6006", f"`{ast.unparse(func)}` calls a method of an object",
                          "a reward program reads only schema variables; add the quantity to the schema "
                          "and take it as a parameter")
        if func.attr not in METHODS:
            self.fail(f".{func.attr}()", "see docs/python_import.md for the methods that are translated")
        self.is_method = True
        receiver = self.t.expr(func.value, self.env, self.mode, allow_dict=True)
        if isinstance(receiver, DictVal):
            if func.attr == "values":
                return Expr("vec", [as_number(e) for e in receiver.items.values()], "float", (len(receiver.items),))
            self.fail(f".{func.attr}()")
        if func.attr in ("item", "tolist"):
            return receiver
        if func.attr in ("float", "double"):
            if receiver.base == "bool":
                return as_float(receiver)
            if func.attr == "double":
                return receiver
            raise Failure(func, "RV6010", "`.float()` of a float tensor rounds it to 32 bits",
                          "drop the call: the reward language computes in 64-bit floats")
        family = "torch" if self.t.torch else "numpy"
        args, kw = [receiver] + self.args(), self.keywords()
        return self.function(func.attr, args, kw, family, func.attr)


# ------------------------------------------------------------------ helpers


def reduced_shape(shape, axis):
    if axis is None:
        return ()
    return (shape[1],) if axis == 0 else (shape[0],)


def as_float(e):
    if e.base == "float":
        return e
    return Expr("call", ["float", [e], None], "float", e.shape)


def index_expr(owner, subs, shape, base):
    return Expr("index", [owner, subs], base, shape)


def choose(cond, a, b, node):
    if not isinstance(a, Expr) or not isinstance(b, Expr):
        raise Failure(node, "RV6010", "the two branches give values that are not numbers")
    if a.base == "bool" and b.base != "bool" or b.base == "bool" and a.base != "bool":
        a, b = as_number(a), as_number(b)
    if a.shape != b.shape:
        raise Failure(node, "RV6010", f"the branches give a {shape_text(a.shape)} and a {shape_text(b.shape)} value",
                      "use where(...) to choose between vectors element by element")
    base = a.base if a.base == b.base else "float"
    return Expr("ifx", [cond, a, b], base, a.shape)


def contains_return(stmt):
    return any(isinstance(n, ast.Return) for n in ast.walk(stmt))


def assigned_names(stmt):
    out = []
    for node in ast.walk(stmt):
        if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            out.append(node.id)
    return out


def copy_dicts(env):
    for k, v in env.items():
        if isinstance(v, DictVal):
            env[k] = DictVal(v.items, v.mutable_global)


def copy_as_load(target):
    node = ast.parse(ast.unparse(target), mode="eval").body
    ast.copy_location(node, target)
    for n in ast.walk(node):
        ast.copy_location(n, target)
    return node


def root_name(node):
    while isinstance(node, (ast.Attribute, ast.Subscript, ast.Call)):
        node = node.func if isinstance(node, ast.Call) else node.value
    return node.id if isinstance(node, ast.Name) else None


def is_docstring(stmt):
    return isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant) and isinstance(stmt.value.value, str)


def describe(node):
    names = {"ListComp": "a list comprehension", "GeneratorExp": "a generator expression",
             "DictComp": "a dict comprehension", "Lambda": "a lambda", "JoinedStr": "an f-string",
             "Starred": "`*` unpacking", "NamedExpr": "`:=`", "Await": "`await`", "Yield": "`yield`",
             "SetComp": "a set comprehension", "Set": "a set"}
    return names.get(type(node).__name__, f"a `{type(node).__name__}` expression")


# ------------------------------------------------------------------ rendering

KEYWORDS = {"reward", "for", "let", "component", "total", "if", "then", "elif", "else", "and", "or", "not",
            "true", "false", "True", "False", "return", "success", "float", "int", "bool"}
RV_FUNCTIONS = {"exp", "expm1", "sigmoid", "tanh", "softplus", "log", "log1p", "log2", "log10", "sqrt", "abs",
                "sign", "relu", "floor", "ceil", "round", "sin", "cos", "tan", "asin", "acos", "atan", "sinh",
                "cosh", "pow", "atan2", "hypot", "min", "max", "clip", "sum", "mean", "prod", "std", "var",
                "norm", "dot", "len", "argmin", "argmax", "with_element", "reshape", "flatten", "any", "all",
                "count", "where", "normalize", "cross", "angle_between", "quat_conj", "quat_mul",
                "quat_rotate", "quat_to_matrix", "transform"}
PREC = {"ifx": 0, "or": 1, "and": 2, "not": 3, "cmp": 4, "+": 5, "-": 5, "*": 6, "/": 6, "//": 6, "%": 6,
        "unary": 7, "**": 8}


class Renderer:
    """Writes the collected statements as a reward program."""

    def __init__(self, t, function, returned):
        self.t, self.function, self.returned = t, function, returned
        self.used_inputs = []

    def text(self):
        comps, success = self.claim_components()
        live = self.live_lets(comps, success)
        live = self.inline_total(live, comps, success)
        self.name_lets(live, comps)
        body = []
        for let in live:
            keyword_ = "component" if let.component else "let"
            body.append(f"    {keyword_} {let.name} = {self.render(let.expr, 0)}")
        for key, e in comps.items():
            if e is not None:
                body.append(f"    component {key} = {self.render(as_float(e), 0)}")
        if success is not None:
            body.append(f"    success = {self.render(success, 0)}")
        body.append(f"    total = {self.render(self.returned.total, 0)}")
        inputs = ", ".join(f"{n}: {type_text(self.t.schema.types[n])}" for n in self.input_order())
        name = identifier(self.t.reward_name or self.function.name)
        return f"reward {name} for {self.t.schema.env}({inputs}) {{\n" + "\n".join(body) + "\n}\n"

    def claim_components(self):
        """Returned keys; a key whose value is a let's own name makes it the component."""
        comps, success = {}, None
        inputs = set(self.t.schema.types)
        for key, e in (self.returned.components or {}).items():
            name = identifier(key)
            if name in inputs or name in KEYWORDS - {"success"}:
                name += "_term"  # a component cannot take an input's name
            if name == "success" and e.base == "bool" and not e.shape:
                success = e
                continue
            if e.shape:
                raise Failure(self.returned.node, "RV6010", f"component `{key}` is a {shape_text(e.shape)}, not a number")
            if e.kind == "ref" and isinstance(e.args[0], Let) and e.args[0].component is None and e.base != "bool":
                e.args[0].component = name
                comps[name] = None
            else:
                comps[name] = e
        return comps, success

    def live_lets(self, comps, success):
        roots = [e for e in comps.values() if e is not None] + [self.returned.total]
        roots += [success] if success is not None else []
        live = set()
        stack = list(roots) + [let.expr for let in self.t.lets if let.component]
        for let in self.t.lets:
            if let.component:
                live.add(id(let))
        while stack:
            e = stack.pop()
            for sub in walk(e):
                if sub.kind == "ref" and isinstance(sub.args[0], Let) and id(sub.args[0]) not in live:
                    live.add(id(sub.args[0]))
                    stack.append(sub.args[0].expr)
        return [let for let in self.t.lets if id(let) in live]

    def inline_total(self, live, comps, success):
        """`let t = e` read only by the total is written `total = e`."""
        total = self.returned.total
        if total.kind != "ref" or not isinstance(total.args[0], Let) or total.args[0].component:
            return live
        target = total.args[0]
        roots = [let.expr for let in live] + [e for e in comps.values() if e is not None]
        roots += [success] if success is not None else []
        for root in roots:
            if any(sub.kind == "ref" and sub.args[0] is target for sub in walk(root)):
                return live
        self.returned.total = target.expr
        return [let for let in live if let is not target]

    def name_lets(self, live, comps):
        taken = set(comps) | set(self.t.schema.types) | KEYWORDS | RV_FUNCTIONS
        for let in live:
            if let.component:
                let.name = let.component
                continue
            base = identifier(let.base_name)
            name, k = base, 2
            while name in taken:
                name, k = f"{base}_{k}", k + 1
            taken.add(name)
            let.name = name

    def input_order(self):
        seen = []
        exprs = [let.expr for let in self.t.lets if let.name] + [self.returned.total]
        exprs += [e for e in (self.returned.components or {}).values()]
        for e in exprs:
            for sub in walk(e):
                if sub.kind == "ref" and isinstance(sub.args[0], str) and sub.args[0] not in seen:
                    seen.append(sub.args[0])
        order = list(self.t.schema.types)
        return sorted(seen, key=order.index)

    def render(self, e, min_prec):
        text, prec = self.raw(e)
        return f"({text})" if prec < min_prec else text

    def raw(self, e):
        k, a = e.kind, e.args
        if k == "num":
            return number_text(a[0]), (9 if a[0] >= 0 else 7)
        if k == "bool":
            return ("true" if a[0] else "false"), 9
        if k == "ref":
            return (a[0] if isinstance(a[0], str) else a[0].name), 9
        if k == "bin":
            op, x, y = a
            p = PREC[op]
            if op == "**":
                return f"{self.render(x, 9)} ** {self.render(y, 8)}", p
            return f"{self.render(x, p)} {op} {self.render(y, p + 1)}", p
        if k == "unary":
            inner = self.render(a[1], 7)
            if inner.startswith(("-", "+")):
                inner = f"({inner})"
            return a[0] + inner, 7
        if k == "not":
            return "not " + self.render(a[0], 3), 3
        if k == "boolop":
            p = PREC[a[0]]
            return f" {a[0]} ".join(self.render(v, p + 1) for v in a[1]), p
        if k == "cmp":
            ops, xs = a
            out = self.render(xs[0], 5)
            for op, x in zip(ops, xs[1:]):
                out += f" {op} {self.render(x, 5)}"
            return out, 4
        if k == "ifx":
            return self.conditional(e), 0
        if k == "call":
            name, args, axis = a
            inner = ", ".join(self.render(x, 0) for x in args)
            return f"{name}({inner}{'' if axis is None else f', axis={axis}'})", 9
        if k == "index":
            return self.render(a[0], 9) + "[" + ", ".join(sub_text(s) for s in a[1]) + "]", 9
        if k == "vec":
            return "[" + ", ".join(self.render(x, 0) for x in a) + "]", 9
        raise ValueError(k)

    def conditional(self, e):
        parts = []
        while e.kind == "ifx":
            cond, a, b = e.args
            word = "if" if not parts else "elif"
            parts.append(f"{word} {self.render(cond, 1)} then {self.render(a, 1)}")
            e = b
        return " ".join(parts) + f" else {self.render(e, 1)}"


def walk(e):
    stack = [e]
    while stack:
        x = stack.pop()
        yield x
        if x.kind in ("bin",):
            stack += [x.args[1], x.args[2]]
        elif x.kind in ("unary",):
            stack.append(x.args[1])
        elif x.kind == "not":
            stack.append(x.args[0])
        elif x.kind in ("boolop", "cmp"):
            stack += x.args[1]
        elif x.kind == "ifx" or x.kind == "vec":
            stack += x.args
        elif x.kind == "call":
            stack += x.args[1]
        elif x.kind == "index":
            stack.append(x.args[0])


def number_text(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if value != value:
        return "(0.0 / 0.0)"
    if value in (float("inf"), float("-inf")):
        return "(1.0 / 0.0)" if value > 0 else "(-1.0 / 0.0)"
    text = repr(value)
    return text if any(c in text for c in ".e") else text + ".0"


def sub_text(s):
    if isinstance(s, slice):
        text = ("" if s.start is None else str(s.start)) + ":" + ("" if s.stop is None else str(s.stop))
        return text + ("" if s.step is None else f":{s.step}")
    return str(s)


def type_text(t):
    base, shape = t
    return base if not shape else f"{base}[{', '.join(str(n) for n in shape)}]"


def identifier(text):
    name = re.sub(r"\W", "_", text)
    if not name or name[0].isdigit():
        name = "c_" + name
    return name


# ------------------------------------------------------------------ entry point


def translate(source, schemas, name=None):
    """The .rv text (or None), the environment and the diagnostics."""
    try:
        tree = ast.parse(source)
    except SyntaxError as e:
        diag = {"line": e.lineno or 1, "column": max(e.offset or 1, 1), "end_column": max(e.offset or 1, 1) + 1,
                "code": "RV6001", "message": f"the file is not valid Python: {e.msg}", "help": ""}
        return None, None, [diag]
    t = Translator(source, tree, [Schema(s) for s in schemas])
    t.reward_name = name
    try:
        rv = t.translate_module()
    except Failure as f:
        t.report(f)
        rv = None
    except RecursionError:
        t.report(Failure(tree, "RV6009", "the expressions nest too deeply to translate"))
        rv = None
    return (rv if not t.diags else None), (t.schema.env if t.schema else None), t.diags


def main(argv):
    options = {"--schema": None, "--schema-json": None, "--name": None}
    paths = []
    it = iter(argv)
    for arg in it:
        if arg in options:
            options[arg] = next(it, None)
        else:
            paths.append(arg)
    if len(paths) != 1 or not (options["--schema"] or options["--schema-json"]):
        print("usage: importer.py REWARD.py (--schema FILE.json | --schema-json TEXT) [--name NAME]", file=sys.stderr)
        return 2
    with open(paths[0], encoding="utf-8") as f:
        source = f.read()
    text = options["--schema-json"]
    if text is None:
        with open(options["--schema"], encoding="utf-8") as f:
            text = f.read()
    desc = json.loads(text)
    rv, env, diags = translate(source, desc["schemas"] if "schemas" in desc else [desc], options["--name"])
    print(json.dumps({"rv": rv, "env": env, "diagnostics": diags}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
