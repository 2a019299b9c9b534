"""The Python package: check, compile, call, batch, the front end, tasks,
the Gymnasium wrappers and every error path (docs/python.md).

Run by ctest as `python_package` with /usr/bin/python3 and PYTHONPATH at
<build>/python; REVOLVEC_BIN names the revolvec binary (its `check` text
is compared with the diagnostics' str()) and REVOLVEC_SOURCE_DIR the tree.
"""
import gc
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import threading
import unittest

import numpy as np
import torch

import revolvec
import revolvec.gym

SOURCE = pathlib.Path(os.environ.get("REVOLVEC_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BIN = os.environ.get("REVOLVEC_BIN", str(SOURCE / "build/cli/revolvec"))

# A pendulum reward whose value is easy to write down by hand.
PENDULUM = """\
# Keep the pole up and the cart near the middle.
reward hand_checked for pendulum(pole_angle: float, cart_position: float, action: float[1]) {
    component upright = 1.0 - abs(pole_angle)
    component centred = -0.5 * cart_position ** 2
    component effort = -0.1 * sum(action * action)
}
"""
MATRIX = """\
reward reach for hand(fingertips: float[5, 3], object_pose: float[7]) {
    component reach = -sum(norm(fingertips - object_pose[0:3], axis=1))
    success = max(norm(fingertips - object_pose[0:3], axis=1)) < 0.05
}
"""


def by_hand(angle, position, action):
    parts = {"upright": 1.0 - abs(angle), "centred": -0.5 * position ** 2, "effort": -0.1 * action * action}
    return sum(parts.values()), parts


class CheckTest(unittest.TestCase):
    def test_text_path_and_pathlike(self):
        from_text = revolvec.check(PENDULUM)
        self.assertEqual(from_text.name, "hand_checked")
        self.assertEqual(from_text.env, "pendulum")
        self.assertEqual(from_text.components, ["upright", "centred", "effort"])
        self.assertEqual(sorted(from_text.inputs), ["action", "cart_position", "pole_angle"])
        path = SOURCE / "envs/pendulum/expert.rv"
        self.assertEqual(revolvec.check(str(path)).name, "expert_pendulum")
        self.assertEqual(revolvec.check(path).file, str(path))

    def test_check_error_has_the_cli_text(self):
        with tempfile.TemporaryDirectory() as tmp:
            bad = pathlib.Path(tmp, "bad.rv")
            bad.write_text("reward bad for pendulum(pole_angle: float) {\n    component up = pole_angel * 2.0\n}\n")
            with self.assertRaises(revolvec.CheckError) as caught:
                revolvec.check(bad)
            cli = subprocess.run([BIN, "check", "--color=never", str(bad)], capture_output=True, text=True)
        self.assertIsInstance(caught.exception, ValueError)
        (d,) = caught.exception.diagnostics
        self.assertEqual((d.code, d.severity, d.line, d.column), ("RV1005", "error", 2, 20))
        self.assertEqual(d.file, str(bad))
        self.assertIn("pole_angel", d.message)
        self.assertTrue(d.helps)
        self.assertIn(str(d), cli.stderr)
        self.assertTrue(cli.stderr.startswith(str(d)))
        self.assertIn(str(d), str(caught.exception))

    def test_task_schema_and_env_options(self):
        hand = SOURCE / "tests/golden/schemas/hand.toml"
        program = revolvec.check(MATRIX, schema=hand)
        self.assertEqual(program.components, ["reach", "success"])
        folder = SOURCE / "tests/data/tasks/reacher_success"
        self.assertEqual(revolvec.check(folder / "expert.rv", task=folder).env, revolvec.task(folder).name)
        with self.assertRaises(revolvec.CheckError):
            revolvec.check(PENDULUM, env="loop")  # pole_angle is not a loop variable
        with self.assertRaises(revolvec.CheckError) as caught:
            revolvec.check(PENDULUM, schema="[environment]\nname = 3\n")
        self.assertTrue(caught.exception.diagnostics[0].code.startswith("RV4"))
        with self.assertRaises(revolvec.CheckError):
            revolvec.check(PENDULUM, task="no_such_task")

    def test_warnings_and_bytes(self):
        program = revolvec.check("reward w for pendulum(pole_angle: float, cart_position: float) {\n"
                                 "    component up = exp(pole_angle)\n}\n")
        self.assertTrue(all(w.severity == "warning" for w in program.warnings))
        with self.assertRaises(revolvec.CheckError) as caught:
            revolvec.check(b"reward x for pendulum() {\n component c = \xff\n}\n")
        self.assertTrue(caught.exception.diagnostics)
        with self.assertRaises(TypeError):
            revolvec.check(42)
        with self.assertRaises(FileNotFoundError):
            revolvec.check("no/such/file.rv")


class CallTest(unittest.TestCase):
    def setUp(self):
        self.program = revolvec.check(PENDULUM)
        self.reward = self.program.compile()

    def test_dict_matches_hand_computation(self):
        total, parts = self.reward({"pole_angle": -0.25, "cart_position": 1.5, "action": [0.5]})
        want_total, want = by_hand(-0.25, 1.5, 0.5)
        self.assertEqual(parts, want)
        self.assertEqual(total, want_total)

    def test_flat_slots_and_numpy_scalars(self):
        slots = np.zeros(self.program.slot_count)
        slots[1], slots[0], slots[4] = -0.25, 1.5, 0.5  # observation[1] is pole_angle, [0] cart_position
        self.assertEqual(self.reward(slots), by_hand(-0.25, 1.5, 0.5))
        values = {"pole_angle": np.float32(-0.25), "cart_position": np.array(1.5), "action": torch.tensor([0.5])}
        self.assertEqual(self.reward(values), by_hand(-0.25, 1.5, 0.5))

    def test_base_variable_covers_its_slices(self):
        values = {"observation": [1.5, -0.25, 0.0, 0.0], "action": [0.5]}
        self.assertEqual(self.reward(values), by_hand(-0.25, 1.5, 0.5))

    def test_opt_levels_agree(self):
        slow = self.program.compile(opt="O0")
        values = {"pole_angle": 0.3, "cart_position": -2.0, "action": [1.0]}
        self.assertEqual(slow(values), self.reward(values))

    def test_matrix_inputs(self):
        reward = revolvec.check(MATRIX, schema=SOURCE / "tests/golden/schemas/hand.toml").compile()
        tips = np.arange(15.0).reshape(5, 3) / 10
        pose = [0.1, 0.2, 0.3, 1, 0, 0, 0]
        total, parts = reward({"fingertips": tips, "object_pose": pose})
        want = -sum(np.linalg.norm(tips - np.array(pose[:3]), axis=1))
        self.assertAlmostEqual(total, want, places=12)
        self.assertEqual(parts["success"], 0.0)
        self.assertEqual(reward({"fingertips": tips.ravel(), "object_pose": pose}), (total, parts))
        near = np.tile(pose[:3], (5, 1))
        self.assertEqual(reward({"fingertips": near, "object_pose": pose})[1]["success"], 1.0)


class BatchTest(unittest.TestCase):
    def setUp(self):
        self.program = revolvec.check(PENDULUM)
        self.reward = self.program.compile()
        rng = np.random.default_rng(7)
        self.n = 257
        self.slots = rng.normal(size=(self.n, self.program.slot_count))

    def rows(self):
        return [self.reward(row) for row in self.slots]

    def assert_matches_rows(self, totals, parts):
        rows = self.rows()
        self.assertEqual(totals.shape, (self.n,))
        np.testing.assert_array_equal(totals, [t for t, _ in rows])
        for name in self.program.components:
            np.testing.assert_array_equal(parts[name], [p[name] for _, p in rows])

    def test_layouts_agree_with_single_calls(self):
        self.assert_matches_rows(*self.reward.batch(self.slots))
        self.assert_matches_rows(*self.reward.batch(np.asfortranarray(self.slots)))
        self.assert_matches_rows(*self.reward.batch(torch.from_numpy(self.slots)))
        self.assert_matches_rows(*self.reward.batch(torch.from_numpy(self.slots.T.copy()).T))
        grad = torch.from_numpy(self.slots.copy()).requires_grad_()
        self.assert_matches_rows(*self.reward.batch(grad))

    def test_c_order_copies_exactly_the_slots_read(self):
        for name in ["box15_revolve_humanoid.rv", "box17_revolve_door.rv", "box13_revolve_driving.rv"]:
            reward = revolvec.compile(SOURCE / "examples/paper" / name)
            x = np.random.default_rng(1).normal(size=(70, reward.program.slot_count))
            in_place, _ = reward.batch(np.asfortranarray(x))
            np.testing.assert_array_equal(reward.batch(x)[0], in_place)
            np.testing.assert_array_equal(reward.batch(x.astype(np.float32))[0],
                                          reward.batch(np.asfortranarray(x.astype(np.float32).astype(np.float64)))[0])

    def test_dict_of_arrays(self):
        by_name = {"observation": self.slots[:, 0:4], "action": self.slots[:, 4]}
        self.assert_matches_rows(*self.reward.batch(by_name))
        by_name = {"pole_angle": self.slots[:, 1], "cart_position": torch.from_numpy(self.slots[:, 0]),
                   "action": self.slots[:, 4:5]}
        self.assert_matches_rows(*self.reward.batch(by_name))

    def test_scalars_broadcast_and_dtypes_convert(self):
        totals, _ = self.reward.batch({"pole_angle": np.zeros(3, np.float32), "cart_position": 1, "action": [0.0]})
        np.testing.assert_array_equal(totals, [0.5, 0.5, 0.5])
        totals, _ = self.reward.batch(self.slots.astype(np.float32))
        self.assertEqual(totals.dtype, np.float64)

    def test_empty_batch(self):
        totals, parts = self.reward.batch(np.zeros((0, self.program.slot_count)))
        self.assertEqual(totals.shape, (0,))
        self.assertEqual(parts["upright"].shape, (0,))

    def test_gil_is_released(self):
        self.reward.batch(self.slots)
        self.assertTrue(self.reward._last_batch_released_gil)
        results = [None, None]

        def run(i):
            results[i] = self.reward.batch(self.slots)[0]

        threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        np.testing.assert_array_equal(results[0], results[1])


class ErrorTest(unittest.TestCase):
    def setUp(self):
        self.program = revolvec.check(PENDULUM)
        self.reward = self.program.compile()
        self.good = {"pole_angle": 0.1, "cart_position": 0.0, "action": [0.0]}

    def assert_input_error(self, pattern, call, *args):
        with self.assertRaisesRegex(revolvec.InputError, pattern):
            call(*args)

    def test_wrong_shapes(self):
        self.assert_input_error(r"'action' is float\[1\], got shape \(2,\)", self.reward,
                                dict(self.good, action=[0.0, 1.0]))
        self.assert_input_error(r"flat array of the schema's 5 slots, got shape \(4,\)", self.reward, np.zeros(4))
        self.assert_input_error(r"use reward.batch", self.reward, np.zeros((2, 5)))
        self.assert_input_error(r"\(N, 5\) array .* got shape \(3, 4\)", self.reward.batch, np.zeros((3, 4)))
        self.assert_input_error(r"'cart_position' has 4 environments, 'pole_angle' has 3", self.reward.batch,
                                {"pole_angle": np.zeros(3), "cart_position": np.zeros(4), "action": np.zeros((3, 1))})
        self.assert_input_error(r"not an array of numbers", self.reward, dict(self.good, action=[[1.0], [1.0, 2.0]]))

    def test_missing_and_unknown_variables(self):
        self.assert_input_error(r"missing variables 'pole_angle', 'cart_position': the program reads them",
                                self.reward, {"action": [0.0]})
        self.assert_input_error(r"missing variable 'action': the program reads it", self.reward.batch,
                                {"pole_angle": np.zeros(2), "cart_position": np.zeros(2)})
        self.assert_input_error(r"unknown variable 'pole_angel'; the schema has: observation, action", self.reward,
                                dict(self.good, pole_angel=0.0))
        self.assert_input_error(r"missing variable 'action'", self.reward,
                                {"observation": [0.0] * 4})

    def test_wrong_dtypes(self):
        with self.assertRaisesRegex(TypeError, r"'pole_angle': expected real numbers, got dtype complex128"):
            self.reward(dict(self.good, pole_angle=1j))
        with self.assertRaisesRegex(TypeError, r"expected real numbers, got dtype <U"):
            self.reward.batch({"pole_angle": np.array(["a", "b"]), "cart_position": 0.0, "action": [0.0]})
        with self.assertRaisesRegex(TypeError, "variable names must be strings"):
            self.reward({1: 0.0})
        with self.assertRaisesRegex(TypeError, "expected real numbers, got dtype object"):
            self.reward(np.array([None] * 5))
        with self.assertRaises(TypeError):
            self.reward("pole_angle")

    def test_nonfinite_policies(self):
        program = revolvec.check("reward nf for pendulum(pole_angle: float) {\n"
                                 "    component up = log(pole_angle)\n    component flat = 1.0\n}\n")
        strict = program.compile(nonfinite="error")
        with self.assertRaisesRegex(revolvec.NonFiniteError, "is nan"):
            strict({"pole_angle": -1.0})
        with self.assertRaisesRegex(revolvec.NonFiniteError, "environment 1: "):
            strict.batch({"pole_angle": np.array([1.0, -1.0, 2.0])})
        self.assertIsInstance(revolvec.NonFiniteError("x"), ArithmeticError)
        for bad in range(19):  # every place of the vectorised scan and of its tail
            angles = np.ones(19)
            angles[bad] = -1.0
            with self.assertRaisesRegex(revolvec.NonFiniteError, f"environment {bad}: "):
                strict.batch({"pole_angle": angles})
        self.assertEqual(strict.batch({"pole_angle": np.ones(19)})[0].tolist(), [1.0] * 19)
        bounded = program.compile(nonfinite="bound", bound=100.0)
        total, parts = bounded({"pole_angle": 0.0})  # log(0) = -inf
        self.assertEqual(parts["up"], -100.0)
        self.assertEqual(bounded.nonfinite_counts["up"]["neg_inf"], 1)
        totals, parts = program.compile(nonfinite="zero").batch({"pole_angle": np.array([1.0, -1.0])})
        np.testing.assert_array_equal(parts["up"], [0.0, 0.0])
        self.assertTrue(np.all(np.isfinite(totals)))
        for bad in [dict(opt="O3"), dict(nonfinite="ignore"), dict(bound=-1.0), dict(bound=math.inf)]:
            with self.assertRaises(ValueError):
                program.compile(**bad)

    def test_closed_reward_and_freed_program(self):
        reward = revolvec.check(PENDULUM).compile()  # the Program object is gone at once
        gc.collect()
        self.assertEqual(reward(self.good)[1]["upright"], 0.9)
        self.assertEqual(reward.program.name, "hand_checked")
        with reward:
            pass
        self.assertTrue(reward.closed)
        with self.assertRaisesRegex(revolvec.ClosedError, "closed"):
            reward(self.good)
        with self.assertRaises(revolvec.ClosedError):
            reward.batch(np.zeros((2, 5)))
        self.assertIn("(closed)", repr(reward))


class FrontEndTest(unittest.TestCase):
    def test_fmt(self):
        self.assertEqual(revolvec.fmt("reward a for pendulum(pole_angle: float) { component c = pole_angle*2 }"),
                         "reward a for pendulum(pole_angle: float) {\n    component c = pole_angle * 2\n}\n")
        with self.assertRaises(revolvec.CheckError):
            revolvec.fmt("reward a for")

    def test_diff_matches_cli(self):
        with tempfile.TemporaryDirectory() as tmp:
            a, b = pathlib.Path(tmp, "a.rv"), pathlib.Path(tmp, "b.rv")
            a.write_text(PENDULUM)
            b.write_text(PENDULUM.replace("-0.5 * cart_position ** 2", "-abs(cart_position)"))
            cli = subprocess.run([BIN, "diff", "--color=never", str(a), str(b)], capture_output=True, text=True)
            self.assertEqual(revolvec.diff(a, b), cli.stdout)
            self.assertIn("centred", revolvec.diff(a, b, format="json"))
            with self.assertRaises(ValueError):
                revolvec.diff(a, b, format="html")

    def test_builtins(self):
        names = {b["name"] for b in revolvec.builtins()}
        self.assertTrue({"exp", "clip", "norm", "where", "quat_to_matrix"} <= names)
        self.assertTrue(all(b["signature"] and b["doc"] for b in revolvec.builtins()))

    def test_tasks(self):
        infos = {t.name: t for t in revolvec.tasks()}
        self.assertTrue({"driving", "humanoid", "door", "loop", "pendulum"} <= set(infos))
        pendulum = infos["pendulum"]
        self.assertIn('name = "pole_angle"', pendulum.schema_text)
        self.assertEqual(pendulum.slot_count, 5)
        self.assertIn("expert_pendulum", pendulum.expert)
        self.assertEqual(revolvec.check(pendulum.expert).name, "expert_pendulum")
        with self.assertRaises(ValueError):
            revolvec.task("no_such_task")


class TaskEnvTest(unittest.TestCase):
    def test_reset_and_step(self):
        env = revolvec.make_task("pendulum")
        obs, info = env.reset(seed=3)
        again, _ = revolvec.make_task("pendulum").reset(seed=3)
        np.testing.assert_array_equal(obs, again)
        self.assertEqual(env.observation_space.shape, obs.shape)
        self.assertEqual(set(info["variables"]), {"observation", "action", "cart_position", "pole_angle",
                                                  "cart_velocity", "pole_angular_velocity"})
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        self.assertIsInstance(reward, float)
        self.assertEqual(reward, info["env_reward"])
        self.assertEqual(info["variables"]["pole_angle"], env.variables[1])
        self.assertIn(terminated, (True, False))

    def test_program_reward_and_episode_end(self):
        expert = revolvec.task("pendulum").expert
        env = revolvec.make_task("pendulum", reward=expert)
        env.reset(seed=0)
        steps, done = 0, False
        while not done:
            _, reward, terminated, truncated, info = env.step([1.0])
            self.assertEqual(reward, info["reward_components"]["upright"])
            done, steps = terminated or truncated, steps + 1
        self.assertGreater(steps, 1)
        with self.assertRaises(RuntimeError):
            env.step([0.0])
        with self.assertRaises(ValueError):
            env.reset(seed=0) and env.step([0.0, 1.0])

    def test_discrete_task_and_wrong_reward(self):
        env = revolvec.make_task("loop")
        env.reset(seed=1)
        self.assertEqual(len(env.step(env.action_space.sample())), 5)
        with self.assertRaisesRegex(ValueError, "for pendulum"):
            revolvec.make_task("loop", reward=revolvec.check(PENDULUM))


class ToyEnv:
    """A Gymnasium-style environment written here: a point that moves by its action."""

    def __init__(self):
        self.action_space = revolvec.gym.Box(-1.0, 1.0, (1,))
        self.observation_space = revolvec.gym.Box(-np.inf, np.inf, (2,))
        self.position = 0.0

    def reset(self, *, seed=None, options=None):
        self.position = 0.0
        return np.array([self.position, 0.0]), {}

    def step(self, action):
        self.position += float(action[0])
        return np.array([self.position, float(action[0])]), -1.0, abs(self.position) > 3, False, {"t": 1}

    def close(self):
        pass


class ToyVectorEnv:
    """N of the toy points stepped at once, Gymnasium's vector API."""

    def __init__(self, n):
        self.positions = np.zeros(n)

    def step(self, actions):
        self.positions += actions[:, 0]
        n = len(self.positions)
        return self.positions.copy(), -np.ones(n), np.zeros(n, bool), np.zeros(n, bool), {}


class WrapperTest(unittest.TestCase):
    def test_reward_wrapper_on_a_toy_env(self):
        def variables(env, observation, action, info):
            return {"pole_angle": observation[0], "cart_position": 0.0, "action": action}

        env = revolvec.gym.RewardWrapper(ToyEnv(), PENDULUM, variables=variables)
        base = revolvec.gym._gymnasium.Wrapper if revolvec.gym._gymnasium else revolvec.gym._Wrapper
        self.assertIsInstance(env, base)
        env.reset()
        obs, reward, terminated, truncated, info = env.step(np.array([0.5]))
        want_total, want = by_hand(0.5, 0.0, 0.5)
        self.assertEqual((reward, info["reward_components"]), (want_total, want))
        self.assertEqual((info["env_reward"], info["t"]), (-1.0, 1))
        self.assertEqual(env.position, 0.5)  # attributes reach the wrapped env
        self.assertEqual(env.action_space.shape, (1,))

    def test_reward_wrapper_on_a_task_uses_its_variables(self):
        program = revolvec.check(PENDULUM)
        env = revolvec.gym.RewardWrapper(revolvec.make_task("pendulum"), program)
        env.reset(seed=2)
        _, reward, _, _, info = env.step([0.3])
        self.assertEqual(reward, program.compile()(info["variables"])[0])

    def test_vector_wrapper(self):
        def variables(env, observations, actions, infos):
            return {"pole_angle": observations, "cart_position": 0.0, "action": actions}

        env = revolvec.gym.VectorRewardWrapper(ToyVectorEnv(4), PENDULUM, variables)
        actions = np.array([[0.5], [-0.5], [1.0], [0.0]])
        _, totals, _, _, infos = env.step(actions)
        for i, a in enumerate(actions[:, 0]):
            self.assertEqual(totals[i], by_hand(a, 0.0, a)[0])
        self.assertEqual(infos["reward_components"]["effort"].shape, (4,))

    def test_wrong_variables_from_the_callable(self):
        env = revolvec.gym.RewardWrapper(ToyEnv(), PENDULUM, variables=lambda *a: {"pole_angle": 1.0})
        env.reset()
        with self.assertRaises(revolvec.InputError):
            env.step(np.array([0.1]))


class DocsTest(unittest.TestCase):
    def test_the_first_example_of_docs_python_md_runs(self):
        text = (SOURCE / "docs/python.md").read_text()
        example = text.split("```python\n", 1)[1].split("```", 1)[0]
        self.assertLessEqual(len(example.strip().splitlines()), 12)

        class Pendulum(ToyEnv):  # InvertedPendulum's observation: cart, angle, and their velocities
            def step(self, action):
                return np.array([0.0, 0.1, 0.0, 0.0]), 1.0, False, False, {}

        stand_in = type(sys)("gymnasium")
        stand_in.make = lambda name: Pendulum()
        printed = []
        saved = sys.modules.get("gymnasium")
        sys.modules["gymnasium"] = stand_in
        try:
            exec(compile(example, "docs/python.md", "exec"), {"print": lambda *a: printed.append(a)})
        finally:
            if saved is None:
                del sys.modules["gymnasium"]
            else:
                sys.modules["gymnasium"] = saved
        (reward, parts), = printed
        self.assertEqual(set(parts), {"upright", "effort"})
        self.assertAlmostEqual(parts["upright"], 1.0 - 0.1 / 0.2, places=15)
        self.assertEqual(reward, parts["upright"] + parts["effort"])


if __name__ == "__main__":
    unittest.main(verbosity=1)
