"""The PyTorch reference for bench_rl: the same SAC and clipped double DQN
(same network sizes, batch sizes and update order) written the usual way in
Python, timed on one thread. The end-to-end rows use a stand-in environment
(random observations from numpy, far cheaper than MuJoCo) and call the
paper's printed Python reward every step, as the paper's method does.
Prints JSON for `bench_rl --python FILE`.

Run with Debian's Python and torch: /usr/bin/python3 bench/rl_python.py
"""
import json
import math
import os
import sys
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'tests', 'python'))
import paper_rewards as pr  # noqa: E402

torch.set_num_threads(1)
torch.manual_seed(0)
rng = np.random.default_rng(0)


def mlp(sizes):
    layers = []
    for i in range(len(sizes) - 1):
        layers.append(nn.Linear(sizes[i], sizes[i + 1]))
        if i + 2 < len(sizes):
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


class Actor(nn.Module):
    def __init__(self, obs, act):
        super().__init__()
        self.trunk = mlp([obs, 256, 256])
        self.trunk.append(nn.ReLU())
        self.mean = nn.Linear(256, act)
        self.log_std = nn.Linear(256, act)

    def sample(self, x):
        h = self.trunk(x)
        mu, log_std = self.mean(h), self.log_std(h).clamp(-20, 2)
        eps = torch.randn_like(mu)
        a = torch.tanh(mu + log_std.exp() * eps)
        logp = (-0.5 * eps.pow(2) - log_std - 0.5 * math.log(2 * math.pi)).sum(1, keepdim=True)
        return a, logp - torch.log(1 - a.pow(2) + 1e-6).sum(1, keepdim=True)


class Sac:
    def __init__(self, obs, act, batch=256):
        self.actor = Actor(obs, act)
        self.q1, self.q2 = mlp([obs + act, 256, 256, 1]), mlp([obs + act, 256, 256, 1])
        self.t1, self.t2 = mlp([obs + act, 256, 256, 1]), mlp([obs + act, 256, 256, 1])
        self.t1.load_state_dict(self.q1.state_dict())
        self.t2.load_state_dict(self.q2.state_dict())
        self.log_alpha = torch.zeros(1, requires_grad=True)
        self.opt_a = torch.optim.Adam(self.actor.parameters(), 3e-4)
        self.opt_q = torch.optim.Adam(list(self.q1.parameters()) + list(self.q2.parameters()), 3e-4)
        self.opt_alpha = torch.optim.Adam([self.log_alpha], 3e-4)
        self.batch, self.target_entropy = batch, -act
        n = 20000
        self.obs, self.next = np.zeros((n, obs), np.float32), np.zeros((n, obs), np.float32)
        self.act, self.rew, self.done = np.zeros((n, act), np.float32), np.zeros((n, 1), np.float32), np.zeros((n, 1), np.float32)
        self.size, self.n = 0, n

    def store(self, o, a, r, o2, d):
        i = self.size % self.n
        self.obs[i], self.act[i], self.rew[i], self.next[i], self.done[i] = o, a, r, o2, d
        self.size += 1

    def act_one(self, o):
        with torch.no_grad():
            a, _ = self.actor.sample(torch.as_tensor(o, dtype=torch.float32).unsqueeze(0))
        return a[0].numpy()

    def update(self):
        idx = rng.integers(0, min(self.size, self.n), self.batch)
        o, a, r = torch.as_tensor(self.obs[idx]), torch.as_tensor(self.act[idx]), torch.as_tensor(self.rew[idx])
        o2, d = torch.as_tensor(self.next[idx]), torch.as_tensor(self.done[idx])
        a_pi, logp = self.actor.sample(o)
        alpha = self.log_alpha.detach().exp()
        alpha_loss = -(self.log_alpha * (logp + self.target_entropy).detach()).mean()
        self.opt_alpha.zero_grad(); alpha_loss.backward(); self.opt_alpha.step()
        with torch.no_grad():
            a2, logp2 = self.actor.sample(o2)
            x2 = torch.cat([o2, a2], 1)
            y = r + 0.99 * (1 - d) * (torch.min(self.t1(x2), self.t2(x2)) - alpha * logp2)
        x = torch.cat([o, a], 1)
        q_loss = 0.5 * (F.mse_loss(self.q1(x), y) + F.mse_loss(self.q2(x), y))
        self.opt_q.zero_grad(); q_loss.backward(); self.opt_q.step()
        xp = torch.cat([o, a_pi], 1)
        a_loss = (alpha * logp - torch.min(self.q1(xp), self.q2(xp))).mean()
        self.opt_a.zero_grad(); a_loss.backward(); self.opt_a.step()
        with torch.no_grad():
            for net, tgt in ((self.q1, self.t1), (self.q2, self.t2)):
                for p, tp in zip(net.parameters(), tgt.parameters()):
                    tp.mul_(0.995).add_(p, alpha=0.005)


class Dueling(nn.Module):
    def __init__(self, obs, n):
        super().__init__()
        self.trunk = nn.Linear(obs, 256)
        self.v = mlp([256, 128, 1])
        self.a = mlp([256, 128, n])

    def forward(self, x):
        h = F.relu(self.trunk(x))
        adv = self.a(h)
        return self.v(h) + adv - adv.mean(1, keepdim=True)


class SumTree:
    def __init__(self, n):
        self.n, self.tree = n, np.zeros(2 * n)

    def set(self, i, p):
        i += self.n
        self.tree[i] = p
        i //= 2
        while i >= 1:
            self.tree[i] = self.tree[2 * i] + self.tree[2 * i + 1]
            i //= 2

    def find(self, mass):
        i = 1
        while i < self.n:
            if mass < self.tree[2 * i]:
                i = 2 * i
            else:
                mass -= self.tree[2 * i]
                i = 2 * i + 1
        return i - self.n


class Dqn:
    def __init__(self, obs, n, cap=8192):
        self.a, self.b, self.ta, self.tb = Dueling(obs, n), Dueling(obs, n), Dueling(obs, n), Dueling(obs, n)
        self.ta.load_state_dict(self.a.state_dict())
        self.tb.load_state_dict(self.b.state_dict())
        self.opt_a, self.opt_b = torch.optim.Adam(self.a.parameters(), 2.5e-4), torch.optim.Adam(self.b.parameters(), 2.5e-4)
        self.tree, self.cap, self.size, self.maxp = SumTree(cap), cap, 0, 1.0
        self.obs, self.next = np.zeros((cap, obs), np.float32), np.zeros((cap, obs), np.float32)
        self.act, self.rew, self.done = np.zeros((cap, 1), np.int64), np.zeros((cap, 1), np.float32), np.zeros((cap, 1), np.float32)
        self.n = n

    def store(self, o, a, r, o2, d):
        i = self.size % self.cap
        self.obs[i], self.act[i], self.rew[i], self.next[i], self.done[i] = o, a, r, o2, d
        self.tree.set(i, self.maxp)
        self.size += 1

    def act_one(self, o):
        with torch.no_grad():
            return int(self.a(torch.as_tensor(o).unsqueeze(0)).argmax())

    def update(self, batch=32, beta=0.4):
        total, seg = self.tree.tree[1], self.tree.tree[1] / batch
        idx = np.array([self.tree.find(seg * (k + rng.random())) for k in range(batch)])
        p = self.tree.tree[idx + self.cap] / total
        w = (min(self.size, self.cap) * p) ** -beta
        w = torch.as_tensor((w / w.max()).astype(np.float32)).unsqueeze(1)
        o, a, r = torch.as_tensor(self.obs[idx]), torch.as_tensor(self.act[idx]), torch.as_tensor(self.rew[idx])
        o2, d = torch.as_tensor(self.next[idx]), torch.as_tensor(self.done[idx])
        with torch.no_grad():
            g = self.a(o2).argmax(1, keepdim=True)
            y = r + 0.99 * (1 - d) * torch.min(self.ta(o2).gather(1, g), self.tb(o2).gather(1, g))
        tda, tdb = self.a(o).gather(1, a) - y, self.b(o).gather(1, a) - y
        la = (w * F.huber_loss(tda, torch.zeros_like(tda), reduction='none')).mean()
        lb = (w * F.huber_loss(tdb, torch.zeros_like(tdb), reduction='none')).mean()
        self.opt_a.zero_grad(); la.backward(); self.opt_a.step()
        self.opt_b.zero_grad(); lb.backward(); self.opt_b.step()
        pr_new = (torch.max(tda.abs(), tdb.abs()).detach().numpy().ravel() + 1e-6) ** 0.9
        for i, q in zip(idx, pr_new):
            self.tree.set(int(i), float(q))
            self.maxp = max(self.maxp, float(q))
        with torch.no_grad():
            for net, tgt in ((self.a, self.ta), (self.b, self.tb)):
                for p_, tp in zip(net.parameters(), tgt.parameters()):
                    tp.mul_(1 - 0.0075).add_(p_, alpha=0.0075)


def rate(fn, n, reps=5):
    """Median over `reps` timings of `n` calls, in calls per second."""
    fn()
    rates = []
    for _ in range(reps):
        t = time.perf_counter()
        for _ in range(n):
            fn()
        rates.append(n / (time.perf_counter() - t))
    return sorted(rates)[len(rates) // 2]


def main():
    out = {}
    sac = Sac(376, 17)
    for _ in range(2000):
        sac.store(rng.normal(size=376), rng.uniform(-1, 1, 17), rng.normal(), rng.normal(size=376), 0.0)
    out['sac_updates_per_second'] = rate(sac.update, 10)
    o = rng.normal(size=376).astype(np.float32)
    out['acting_us'] = 1e6 / rate(lambda: sac.act_one(o), 1000)
    dqn = Dqn(28, 66)
    for _ in range(5000):
        dqn.store(rng.normal(size=28), rng.integers(0, 66), rng.normal(), rng.normal(size=28), 0.0)
    out['dqn_updates_per_second'] = rate(dqn.update, 100)

    def sac_step():  # stand-in environment, the printed humanoid reward, one update per step
        obs = rng.normal(size=376)
        a = sac.act_one(obs.astype(np.float32))
        nxt = rng.normal(size=376)
        r, _ = pr.box15(nxt)
        sac.store(obs, a, r, nxt, 0.0)
        sac.update()
    out['sac_end_to_end_steps_per_second'] = rate(sac_step, 10)
    step = [0]

    def dqn_step():  # stand-in environment, the printed driving reward, an update every 5 steps
        obs = rng.normal(size=28).astype(np.float32)
        a = dqn.act_one(obs)
        r, _ = pr.box13(0.0, 0.0, 9.5, False, 0.2, [0.1, 0.0, 0.05, 0.1])
        dqn.store(obs, a, r, rng.normal(size=28), 0.0)
        step[0] += 1
        if step[0] % 5 == 0:
            dqn.update()
    out['dqn_end_to_end_steps_per_second'] = rate(dqn_step, 1000)
    json.dump(out, sys.stdout)
    print()


if __name__ == '__main__':
    main()
