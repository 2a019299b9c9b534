#include "compiler/diagnostics/codes.h"

namespace rv {

namespace {

constexpr Severity E = Severity::Error;
constexpr Severity W = Severity::Warning;

constexpr CodeInfo kCodes[] = {
    // ------------------------------------------------------------ input
    {"RV0001", E, "cannot read the file",
     R"(The path does not name a readable file: it does not exist, it is a
directory, or reading it failed. `revolvec check` exits with status 2 (a usage
or I/O problem, not a problem in a program).)"},
    {"RV0002", E, "file too large",
     R"(Reward programs are short (the paper's largest is under 60 lines). Files
over the limit (1 MiB by default) are rejected before they are read in full, so
a wrong path or a log file passed by mistake costs nothing.)"},
    {"RV0003", E, "not UTF-8 text",
     R"(A program must be UTF-8 text without NUL bytes. The error points at the
first byte that is not valid UTF-8. This usually means a binary file was passed,
or the text was saved in another encoding (Latin-1, UTF-16).)"},
    {"RV0004", E, "empty program",
     R"(The file holds nothing but whitespace and comments. A program has the form

    reward NAME for ENV(input: type, ...) {
        component c = ...
    })"},
    // ------------------------------------------------------------ syntax
    {"RV0100", E, "unexpected character",
     R"(The character cannot start any token of the language. Letters outside
ASCII are allowed only in comments; typographic quotes, `$`, `@`, `?` and
backquotes have no meaning in a reward program.)"},
    {"RV0101", E, "syntax error",
     R"(The parser found a token where the grammar does not allow it. The message
says what was found and, when the choice is small, what was expected. Common
causes: Python-style `if c:` blocks (the language uses braces: `if c { ... }`),
a missing closing bracket, or a statement that does not start with `let`,
`component`, `total` or `if`.)"},
    {"RV0102", E, "malformed number",
     R"(Text that starts like a number but is not one: `1e` (exponent without
digits), `1.2.3`, `0x1F` (no hexadecimal literals), `2x` (write `2 * x`).
Numbers are decimal: `3`, `0.5`, `.5`, `1e-5`, `2.5E3`.)"},
    {"RV0103", E, "number out of range",
     R"(A float literal that overflows to infinity or underflows to zero (such as
`1e999` or `1e-400`), or an integer literal beyond 64 bits. Infinite and NaN
constants are not allowed in programs; write a large finite bound instead.)"},
    {"RV0104", E, "nesting too deep",
     R"(Expressions or blocks nest more deeply than the limit (100 levels of
brackets, operators or `if`s, or an expression tree deeper than 400). Reward
programs never need this; the limit keeps the compiler's stack bounded on any
input. Name intermediate values with `let` to flatten the expression.)"},
    {"RV0105", E, "operator from another language",
     R"(`&&`, `||`, `!` and `^` are not operators here. Write `and`, `or`, `not`,
and `**` for powers (in Python `^` is bitwise exclusive or, never a power).)"},
    {"RV0106", E, "assignment without `let`",
     R"(Every name is introduced once, with `let` (an intermediate value) or
`component` (a named reward term); names cannot be reassigned. Instead of

    speed_score = -1
    if ok { speed_score = 1 }

write a conditional, or define the name on every branch:

    let speed_score = if ok then 1.0 else -1.0)"},
    {"RV0107", E, "`return` statement",
     R"(A program does not return anything. Its reward terms are its `component`s
and its total is `total = ...` (or, when `total` is omitted, the sum of the
components).)"},
    {"RV0108", E, "Python-style conditional expression",
     R"(`a if c else b` is written `if c then a else b`. Chains use `elif`:
`if c1 then a elif c2 then b else d`.)"},
    {"RV0109", E, "attribute access",
     R"(There are no objects or attributes: `env.speed`, `self.x` and
`obs.torso_z` are not values. Declare the variable as an input of the program,
`reward r for driving(speed: float)`, and use its plain name.)"},
    {"RV0111", E, "a batch dimension or several subscripts",
     R"(A program sees the variables of one environment, so there is no batch
dimension to slice: `x[:, 0:3]` and `x[..., 2]`, as a PyTorch reward batched
over environments writes them, are `x[0:3]` and `x[2]` here. Vectors are
one-dimensional and take one index or slice.)"},
    {"RV0112", E, "keyword argument",
     R"(Built-ins take their arguments by position, in the order `revolvec
builtins` lists: `clip(x, 0.0, 1.0)`, not `clip(x, min=0.0, max=1.0)`.
Reductions (`sum`, `mean`, `norm`, ...) always run over the whole vector,
so `dim=` and `axis=` have nothing to choose: leave them out.)"},
    {"RV0113", E, "keyword used as a name",
     R"(`reward`, `total`, `component` and `let` are keywords. A Python reward
often starts `reward = 0.0` and adds terms to it; here each term is a
`component NAME = ...`, and the reward is their sum, or `total = ...` when it
is something else.)"},
    {"RV0114", E, "accumulation (`+=`, `-=`, `*=`, `/=`)",
     R"(Names are defined once and never updated, so `r += x` has no meaning.
A reward built up term by term is a list of components,

    component speed = ...
    component lane = -0.3 * min_pos ** 2

whose sum is the reward; a value scaled in place is a new name,
`let scaled = r * k`.)"},
    {"RV0110", E, "string literal",
     R"(There are no strings in reward programs. Python rewards often keep their
terms in a dictionary (`reward_components["speed"] = ...`); here each term is
a component: `component speed = ...`, and its name is what the logs and the
LLM see.)"},
    // ------------------------------------------------------------ names
    {"RV1001", E, "unknown environment",
     R"(The environment named after `for` has no schema. `revolvec envs` lists the
environments revolvec knows; `--schema FILE` checks against a schema of your
own, `--env NAME` against another environment.)"},
    {"RV1002", E, "input not declared by the environment",
     R"(A program's inputs may only be variables the environment declares in its
schema (or named slices of them). The message suggests the nearest declared
names; `revolvec envs show ENV` lists them all with types and units.)"},
    {"RV1003", E, "input type differs from the declaration",
     R"(An input's annotated type must be exactly the type the environment
declares, e.g. `action_list: float[4]` when the schema says float[4]. Types are
never converted at the boundary: a mismatch usually means the program assumes a
different variable than the one the environment provides.)"},
    {"RV1004", E, "duplicate input",
     R"(The same variable appears twice in the input list. Remove one.)"},
    {"RV1005", E, "unknown name",
     R"(The name is not an input, a `let` or a `component` defined before this
point. Names must be defined before they are used (there are no forward
references), and a variable of the environment must be listed among the
program's inputs to be used.)"},
    {"RV1006", E, "duplicate definition",
     R"(A name is defined twice, or a `let`/`component` reuses the name of an
input. Every name has exactly one definition in a scope; use a new name for a
new value. Two branches of one `if` may define the same name: that is how a
value depends on a condition.)"},
    {"RV1007", E, "unknown function",
     R"(The function is not a built-in. `revolvec builtins` lists them (exp, log,
sqrt, abs, clip, sigmoid, tanh, std, norm, ...). There are no user-defined
functions.)"},
    {"RV1008", E, "module prefix on a function",
     R"(Built-ins are called by their plain names: `exp(x)`, not `np.exp(x)` or
`math.exp(x)`; `norm(v)`, not `np.linalg.norm(v)`.)"},
    {"RV1009", E, "`total` defined more than once",
     R"(`total` is the program's reward and is defined at most once (or once on
each branch of an `if`). To transform a total, compute it with a `let` first:

    let raw = a + b
    total = clip(raw, -1.0, 1.0))"},
    {"RV1010", E, "name defined on some branches only",
     R"(A name defined inside an `if` is visible after the `if` only when every
branch defines it (and there is an `else`). Define it on the missing branches,
or compute it with a conditional expression before the `if`.)"},
    {"RV1011", E, "component or total defined on some branches only",
     R"(A component or `total` set inside an `if` must be set on every branch,
including an `else`, so that it has a value at every step. A component that
is zero unless a condition holds is written

    component bonus = if door_open then 10.0 else 0.0)"},
    {"RV1012", E, "program defines no reward",
     R"(The program has neither a `component` nor a `total`. Define at least one
component (the total is then the sum of the components) or a `total`.)"},
    {"RV1013", E, "function used as a value",
     R"(A built-in function name was used without calling it. Call it:
`exp(x)`, `len(v)`.)"},
    {"RV1014", E, "too many components",
     R"(A program defines more than 256 components. Reward programs have a
handful; the limit bounds the cost of summing them and of tracking their
statistics. Combine related terms into one component.)"},
    // ------------------------------------------------------------ types
    {"RV2001", E, "operator applied to the wrong types",
     R"(Arithmetic takes numbers (int or float, scalars or float vectors),
comparisons take numeric scalars (`==` and `!=` also bools), and `and`, `or`,
`not` take bools. A bool is never silently used as a number: write
`float(collision)` or `if collision then 1.0 else 0.0`.)"},
    {"RV2002", E, "wrong number of arguments",
     R"(The built-in takes a different number of arguments. The note lists its
signatures; `revolvec builtins` shows all of them.)"},
    {"RV2003", E, "arguments do not match the built-in",
     R"(No signature of the built-in accepts the argument types. For example
`std` takes a vector (`std(action_list)`), `dot` two vectors of the same
length, and math functions take numbers, not bools.)"},
    {"RV2004", E, "condition is not a bool",
     R"(The condition of `if` and the operands of `and`, `or`, `not` must be bools.
Numbers have no truth value: write `speed > 0.0`, not `speed`.)"},
    {"RV2005", E, "branches have different types",
     R"(The branches of a conditional (or the definitions of one name on the
branches of an `if`) must have the same type; int and float mix (the result
is float), a scalar mixes with a vector (it is broadcast), bool mixes only with
bool.)"},
    {"RV2006", E, "vector lengths differ",
     R"(Elementwise operations on two vectors need equal lengths: a float[3] and a
float[4] cannot be added. Slice one of them, e.g. `v[0:3]`.)"},
    {"RV2007", E, "index out of bounds",
     R"(Indices and slice bounds are checked when the program is compiled. For a
float[N], valid indices are 0 to N-1 and -N to -1 (counting from the end);
slice bounds lie in 0..N (or -N..-1).)"},
    {"RV2008", E, "index is not a constant integer",
     R"(Indices and slice bounds must be integers known when the program is
compiled: literals, `let` names bound to such constants, and arithmetic on
them (`+ - * //`, `len(v)`). A computed index such as `v[int(speed)]` is not
allowed; it could fall outside the vector at run time.)"},
    {"RV2009", E, "subscript of a value that is not a vector",
     R"(Only vectors (float[N]), matrices (float[N, M]) and masks can be indexed or
sliced.)"},
    {"RV2010", E, "component is not a number",
     R"(A component is a scalar reward term: a float (or an int, converted to
float). A bool or a vector cannot be a component; convert it, e.g.
`float(collision)`, `norm(v)`, `sum(v)`.)"},
    {"RV2011", E, "total is not a number",
     R"(`total` must be a float scalar (ints are converted). Reduce a vector with
`sum`, `mean` or `norm`; convert a bool with `float(...)`.)"},
    {"RV2012", E, "empty slice",
     R"(The slice selects no elements (its start is not before its end). Vectors
have at least one element.)"},
    {"RV2013", E, "invalid vector literal",
     R"(A vector literal `[a, b, c]` needs at least one element, and its elements
must be numeric scalars (a float[N]), bools (a mask bool[N]), or rows of
one length (a matrix float[N, M]).)"},
    {"RV2014", E, "invalid type",
     R"(Types are `float`, `int`, `bool`, `float[N]` and `float[N, M]` with positive integers.
Python types such as `list`, `np.ndarray` or `float[]` are not types here; the
environment's schema gives each variable's exact type.)"},
    {"RV2015", E, "invalid success output",
     R"(`success = c` says whether the task is done at this step, beside the
reward: `c` is a bool (reduce a mask with `all` or `any`), set once, outside
any `if` (write `success = if a then b else c` instead). Its statistics go by
the name `success`, so no component may have that name too.)"},
    // ------------------------------------------------------------ lints
    {"RV3001", W, "transform scaled by a bare literal",
     R"(A transform such as exp, sigmoid, tanh or softplus is scaled by a literal,
as in `exp(-d / 0.1)`. Name the scale as a temperature so the LLM (and you) can
tune it on its own:

    let dist_temp = 0.1
    component near = exp(-d / dist_temp))"},
    {"RV3002", W, "input never used",
     R"(An input is declared but the program does not read it. Remove it from the
input list, or use it.)"},
    {"RV3003", W, "constant component",
     R"(The component does not depend on any input, so it adds the same value at
every step and teaches the policy nothing (it only shifts the return).)"},
    {"RV3004", W, "component ignored by `total`",
     R"(An explicit `total` does not use this component, so the component is
logged and fed back to the LLM but has no effect on training. Use it in
`total`, drop `total` (then it is the sum of the components), or turn the
component into a `let`.)"},
    {"RV3005", W, "`let` never used",
     R"(A named value is defined but never used. Remove it, or use it (a
temperature that is defined but not applied is a common mistake).)"},
    {"RV3006", W, "no components",
     R"(The program defines its reward with `total = ...` alone. It trains the
same, but its per-component statistics, and so the feedback the LLM reads
after training, are empty. Name the reward's terms with `component` and
let the total sum them (or combine them in `total`).)"},
    {"RV3007", W, "success can never be true",
     R"(The program's `success = c` follows from constants alone and is false, so
every step and every episode counts as a failure and the success rate in the
statistics and the feedback is 0 whatever the policy does.)"},
    // ------------------------------------------------------------ schemas
    {"RV4001", E, "schema is not valid TOML",
     R"(An environment schema file could not be parsed as TOML. The message gives
the position of the error in the schema file.)"},
    {"RV4002", E, "invalid schema",
     R"(The schema parsed as TOML but does not describe an environment: a field is
missing or has the wrong type, a type string is not a type, names repeat, or a
named slice falls outside its variable. See docs/language.md, "Environment
schemas", for the format.)"},
    // ------------------------------------------------------------ task folders
    {"RV5001", E, "task folder file missing",
     R"(A task folder (docs/tasks.md) holds at least task.toml, schema.toml and
expert.rv; a file task.toml names (fitness.program, mujoco.model) must be there
too. A variant (task.variant_of) may leave out any file its base has.
`revolvec task new NAME` writes a folder with every required file.)"},
    {"RV5002", E, "task.toml is not valid TOML",
     R"(task.toml could not be parsed as TOML; the position is where the parser
stopped. Common causes: a string without quotes, a table header written twice,
an inline table split over several lines.)"},
    {"RV5003", E, "invalid task.toml key or value",
     R"(task.toml parsed, but a key is unknown (the message suggests the nearest
known one), a value has the wrong type, lies outside its bounds, or is not one
of the allowed words. `revolvec task --help-config` lists every key with its
meaning; docs/tasks.md has the same table.)"},
    {"RV5004", E, "conflicting task declarations",
     R"(Two declarations of the task cannot both hold: an aspect label or an
aspect's component appears twice, or schema.toml declares a variable named like
one of the episode variables every task's fitness sees (`episode_step`, `time`,
`terminated`, `truncated`).)"},
    {"RV5005", E, "inconsistent task",
     R"(The task's parts do not fit together: a program in the folder is written
for another task, aspects.rv lacks the component an aspect names, policy.rv has
not one component per action, the action space is described inconsistently,
`variant_of` names no built-in task, a built-in simulator is asked for where no
folder has one, or the stated control period disagrees with the model.)"},
    {"RV5006", E, "name not in the model or schema",
     R"(A generic MuJoCo task maps each variable to a quantity of the model by the
name of a body, joint, site, sensor or actuator (docs/tasks.md, "Variable
sources"), starts from a named keyframe, and observes named variables. The
named element is not in the MJCF model, or the source is not one revolvec
knows; the message lists what the model has.)"},
    {"RV5007", E, "actions do not fit the model",
     R"(A generic MuJoCo task takes one action per actuator, as a box. The stated
size differs from the model's actuator count, or `action_to_ctrl = "scale"`
maps into a control range an actuator does not declare (give it `ctrlrange`,
or use `direct`).)"},
    {"RV5008", E, "model cannot be loaded",
     R"(MuJoCo rejected the task's MJCF model (the message is MuJoCo's, with the
element at fault), or the simulator could not be made from the folder. Open the
model in MuJoCo's `simulate` to see the same error in context.)"},
    {"RV5009", E, "variable size does not match its source",
     R"(A variable's type in schema.toml has a different number of slots than
the model quantity it is filled from (say `float[3]` from a joint with 7 qpos
values, or a list of sources whose sizes add up differently). Change the type
or the source; the message gives both sizes.)"},
    // ------------------------------------------------------------ revolvec import (Python)
    {"RV6001", E, "Python syntax error",
     R"(`revolvec import` could not parse the file as Python 3 (the message is
Python's own). Text extracted from a PDF often breaks a comment or an
expression across lines; join the broken line back onto its statement.)"},
    {"RV6002", E, "no reward function",
     R"(The file defines no function. The importer translates the function named
`compute_reward`, or else the last function of the file (the others are
helpers it may inline).)"},
    {"RV6003", E, "parameter not in the schema",
     R"(Each parameter of the reward function is a variable of the task's schema,
matched by name (a parameter with a constant default is a constant). Rename
the parameter to the variable it stands for (the message lists close names;
`revolvec tasks show TASK` lists them all), or add the variable to the
schema.)"},
    {"RV6004", E, "loop over a value",
     R"(The reward language has no loops. `for i in range(N)` with a constant N and
loops over the items of a components dictionary are unrolled; a loop over a
vector, a `while` loop, or `break`/`continue` are not. Write the loop as a
vector operation: `sum(v)`, `norm(a - b)`, `where(v > 0, v, 0)`.)"},
    {"RV6005", E, "state kept between calls",
     R"(A reward program sees one step and keeps nothing between steps: `global`,
assignments to `self.` or function attributes, module-level lists and
dictionaries that the function changes, and mutable default arguments all
carry values from one call to the next. Give the quantity to the program as
a schema variable (a previous action, a step counter) instead.)"},
    {"RV6006", E, "attribute of an object",
     R"(The function reads an attribute or calls a method of an object (`env.foo`,
`self.sim.data.qpos`) that the reward program cannot see. Add the quantity to
the task's schema and take it as a parameter of the function.)"},
    {"RV6007", E, "unknown function",
     R"(The call is neither a numpy, torch or math function with a counterpart in
the reward language (docs/python_import.md lists them) nor a helper defined
in the same file. Write it with the built-ins (`revolvec builtins`) or define
the helper in the file.)"},
    {"RV6008", E, "unsupported import",
     R"(Only numpy, torch, math and typing are understood; a reward that needs
another library (scipy, a simulator's module) cannot be translated. Write
what it computes with numpy functions.)"},
    {"RV6009", E, "construct not translated",
     R"(A Python construct with no counterpart in the reward language: a
comprehension, a lambda, `try`, `with`, `print`, element assignment into a
vector, and others. Write the computation with expressions, conditionals and
the built-in vector functions.)"},
    {"RV6010", E, "value cannot be typed",
     R"(The importer follows the type and shape of every value (float, int, bool,
vector, matrix, mask) as the reward language checks them. This value breaks
a rule: shapes that do not broadcast, the truth value of a vector, an index
that is not a constant, `and`/`or` of numbers, a component that is not a
number.)"},
    {"RV6011", E, "return not translated",
     R"(The function returns the total and a dictionary of components (or the
total alone) on every path; each return gives the same keys. A return that
is missing, gives other keys, or gives other values cannot be translated.)"},
    {"RV6012", E, "name not defined",
     R"(A name is read where Python would not have it: it is defined on one branch
of an `if` only, is not defined at all, or the dictionary has no such key
there.)"},
};

}  // namespace

std::span<const CodeInfo> all_codes() { return kCodes; }

std::string codes_markdown() {
  std::string out = "| code | kind | meaning |\n|---|---|---|\n";
  for (const CodeInfo& info : kCodes) {
    out += "| " + std::string(info.code) + " | " +
           (info.severity == Severity::Error ? "error" : "warning") + " | " +
           std::string(info.title) + " |\n";
  }
  return out;
}

const CodeInfo* find_code(std::string_view code) {
  for (const CodeInfo& info : kCodes) {
    if (info.code == code) return &info;
  }
  return nullptr;
}

}  // namespace rv
