"""revolvec from Python: reward programs checked, JIT-compiled and evaluated.

    import revolvec
    program = revolvec.check("reward.rv", task="humanoid")   # CheckError with .diagnostics if it does not check
    reward = program.compile()                              # native code, O2
    total, parts = reward({"forward_velocity": 1.2, ...})   # one environment
    totals, parts = reward.batch({"forward_velocity": v})   # N environments, numpy arrays (the GIL is released)

A program is given as its text or as a path (a str ending in .rv or naming
an existing file, or any os.PathLike). docs/python.md is the guide.
"""
import os

from . import _core
from ._core import (CheckError, ClosedError, Diagnostic, InputError, NonFiniteError, Program, Reward,
                    builtins)

__all__ = ["check", "compile", "fmt", "diff", "tasks", "task", "make_task", "builtins", "Program", "Reward",
           "Diagnostic", "TaskInfo", "CheckError", "InputError", "NonFiniteError", "ClosedError"]


def _is_path(value):
    if isinstance(value, os.PathLike):
        return True
    if not isinstance(value, str) or "\n" in value or "{" in value:
        return False
    return value.endswith((".rv", ".toml")) or os.path.isfile(value)


def _text(value, what):
    """(name, text) of a program or schema given as text or as a path.

    Files are read as bytes, so text that is not UTF-8 gets the front end's
    diagnostic rather than a UnicodeDecodeError."""
    if _is_path(value):
        path = os.fspath(value)
        with open(path, "rb") as f:
            return path, f.read()
    if isinstance(value, bytes):
        return "<bytes>", value
    if isinstance(value, str):
        return "<string>", value
    raise TypeError(f"{what} must be source text or a path, not {type(value).__name__}")


def check(program, task=None, schema=None, env=None, lint=True):
    """Checks a reward program and returns a Program.

    task: a built-in task's name or a task folder's path (its schema);
    schema: a schema.toml path or text; env: check against this built-in
    environment instead of the one the program names. Raises CheckError,
    whose .diagnostics hold each message (str() of one is what
    `revolvec check` prints)."""
    task = None if task is None else os.fspath(task)
    return _core._check(_text(program, "program"), task, None if schema is None else _text(schema, "schema"),
                        env, lint)


def compile(program, task=None, schema=None, opt="O2", nonfinite="bound", bound=1e6):
    """check(program, task, schema).compile(opt, nonfinite, bound)."""
    return check(program, task=task, schema=schema).compile(opt=opt, nonfinite=nonfinite, bound=bound)


def fmt(program):
    """The program in canonical form (as `revolvec fmt`); CheckError on a syntax error."""
    return _core._fmt(_text(program, "program"))


def diff(before, after, format="text"):
    """The component summary and line diff of two programs, as `revolvec diff` prints them."""
    return _core._diff(_text(before, "before"), _text(after, "after"), format)


class TaskInfo:
    """What a task declares: name, title, description, fitness, actions,
    observation, aspects, max_episode_steps, expert (program text),
    variables (list of dicts: name, type, unit, description, slot, size,
    slice_of), slot_count, schema_text and task_toml."""

    def __init__(self, fields):
        self.__dict__.update(fields)

    def __repr__(self):
        return f"<revolvec.TaskInfo {self.name}: {self.title}>"


def tasks():
    """Every built-in task, as TaskInfo."""
    return [TaskInfo(d) for d in _core._tasks()]


def task(name_or_dir):
    """One task, built-in by name or a task folder by path (ValueError with the folder's problems)."""
    return TaskInfo(_core._task(os.fspath(name_or_dir)))


def make_task(name_or_dir, reward=None, seed=None):
    """A task's simulator in Gymnasium's calling convention (revolvec.gym.TaskEnv)."""
    from .gym import TaskEnv
    return TaskEnv(name_or_dir, reward=reward, seed=seed)
