"""stable-baselines3 PPO or SAC on coachgym's native vector env, trained on seeds 1-3, evaluated on held-out learners.

    pip install torch stable-baselines3      # see bindings/README.md for the install routes
    OMP_NUM_THREADS=1 python bindings/examples/sb3_train.py --algo sac --env-id coachgym/TargetHitting-v0

Training uses ``NativeVecEnv`` (``sb3_native.py``, next to this file) with 16 sub-envs on learners of population
seeds 1, 2 and 3 and ``reward="progress"``. ``--algo ppo`` (the default) runs the README's PPO recipe:
``n_steps=64``, ``batch_size=256``, ``gamma=0.99``, ``gae_lambda=0.95``, ``n_epochs=10``,
``learning_rate=3e-4``. ``--algo sac`` runs SAC with ``train_freq=1`` (every vector step, 16 transitions),
``gradient_steps=2``, ``learning_starts=2000``, ``batch_size=256``, a 200,000-transition buffer and
``learning_rate=3e-4`` (stable-baselines3's defaults otherwise: automatic entropy, ``tau=0.005``). The
evaluation is held out: learners ``0..eval_learners`` of ``--eval-seed`` (default 11), one episode each, the
policy's deterministic action against no help ``(alpha, c) = (0, 1)``, the constant ``(0.5, 1)`` (the PV
paper's method) and the untrained network, on the same learners. Each comparison is ``coachgym.paired`` on the
per-learner progress returns (trained minus other): since the progress return is
``(P_0 - retention) / error_ref`` with ``P_0`` fixed per learner, a positive difference is a retention gain in
units of ``error_ref``. ``--val-learners`` adds an in-sample validation (learners 50000.. of seed 1, never
trained on), for choosing settings without looking at the held-out seed. Training is reproducible: the same
arguments give the same network (torch on one thread). Prints one JSON line with the result; the figures
measured with it are in bindings/README.md:

    python bindings/examples/sb3_train.py --algo sac --env-id coachgym/TargetHitting-v0 --total-timesteps 50000
    python bindings/examples/sb3_train.py --env-id coachgym/TargetHitting-v0 --log-std-init -0.5
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import time
from typing import Any

import numpy as np
import torch
from sb3_native import NativeVecEnv
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.vec_env import VecMonitor

import coachgym


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--algo", default="ppo", choices=["ppo", "sac"])
    p.add_argument("--env-id", default="coachgym/BallReturn-v0", choices=coachgym.ENV_IDS)
    p.add_argument("--total-timesteps", type=int, default=200_000)
    p.add_argument("--seed", type=int, default=1, help="seed of the network's initialisation and sampling")
    p.add_argument("--num-envs", type=int, default=16)
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--learning-rate", type=float, default=3e-4)
    p.add_argument("--n-epochs", type=int, default=10, help="PPO only")
    p.add_argument("--log-std-init", type=float, default=0.0, help="PPO only: initial log std of the Gaussian")
    p.add_argument("--gradient-steps", type=int, default=2, help="SAC only: updates per vector step")
    p.add_argument("--init-alpha", type=float, default=None,
                   help="SAC only: start the policy near (alpha, c = 1) (its output bias set to that action, "
                        "squashed to 0.995 of the box, its weights scaled by 0.01); default: the box's middle")
    p.add_argument("--threads", type=int, default=1, help="torch and env threads (0: env uses one per core)")
    p.add_argument("--probe-settle", type=int, default=coachgym.DEFAULT_PROBE_SETTLE,
                   help="the training env's probe_settle (0: the former probe; evaluation's paired differences "
                        "are retention gains whatever the probe)")
    p.add_argument("--eval-seed", type=int, default=11, help="held-out population seed (never 1-3)")
    p.add_argument("--eval-learners", type=int, default=64)
    p.add_argument("--val-learners", type=int, default=48,
                   help="in-sample validation on learners 50000.. of seed 1 (unused in training; 0: skip)")
    p.add_argument("--save", default=None, help="where to save the trained model (default: not saved)")
    args = p.parse_args(argv)
    if args.init_alpha is not None and args.algo != "sac":
        p.error("--init-alpha is for --algo sac only")
    return args


def start_near(model: SAC, env_id: str, alpha: float) -> None:
    """Moves the untrained SAC actor's mean action to about ``(alpha, c = 1)``: the output layer's bias to that
    unit action (inside the tanh squashing, so at most 0.995 of the box) and its weights scaled by 0.01."""
    unit = np.clip(unit_action(env_id, alpha, 1.0), -0.995, 0.995)
    with torch.no_grad():
        model.actor.mu.weight.mul_(0.01)
        model.actor.mu.bias.copy_(torch.as_tensor(np.arctanh(unit), dtype=torch.float32))


def returns(env_id: str, policy: Any, seed: int, learners: int, threads: int, first: int = 0) -> np.ndarray:
    """Progress return of ``policy(obs) -> unit actions`` on learners ``first..first + learners`` of ``seed``,
    one episode each."""
    cls = coachgym.BallReturnVectorEnv if "BallReturn" in env_id else coachgym.TargetHittingVectorEnv
    envs = cls(learners, unit_actions=True, reward="progress", threads=threads)
    obs, _ = envs.reset(seed=[seed] * learners, options={"learner": list(range(first, first + learners))})
    total, done = np.zeros(learners), np.zeros(learners, bool)
    while not done.all():
        obs, r, term, trunc, _ = envs.step(np.asarray(policy(obs), np.float64))
        total += np.where(done, 0.0, r)
        done |= term | trunc
    envs.close()
    return total


def unit_action(env_id: str, alpha: float, c: float) -> list[float]:
    """``(alpha, c)`` as the env's unit action in ``[-1, 1]^2``."""
    cls = coachgym.BallReturnVectorEnv if "BallReturn" in env_id else coachgym.TargetHittingVectorEnv
    lo, hi = cls(1).core.c_range
    return [2.0 * alpha - 1.0, 2.0 * (c - lo) / (hi - lo) - 1.0]


def constant(env_id: str, alpha: float, c: float = 1.0) -> Any:
    """The constant schedule ``(alpha, c)`` as unit actions (``alpha = 0, c = 1``: no help)."""
    unit = unit_action(env_id, alpha, c)
    return lambda obs: np.tile(unit, (obs.shape[0], 1))


def compare(x: np.ndarray, y: np.ndarray) -> dict[str, Any]:
    """``coachgym.paired(x, y)`` with the standard error of the mean difference (``mean / (d_z sqrt(n))``); a
    policy that acts exactly like the other one on every learner (e.g. an alpha clipped to 0) ties."""
    if np.array_equal(x, y):
        return {"mean_diff": 0.0, "se": 0.0, "lower": 0.0, "upper": 0.0, "p": 1.0, "better_for": 0, "n": len(x)}
    r = coachgym.paired(x.tolist(), y.tolist())
    se = abs(r["mean_diff"] / (r["cohen_dz"] * math.sqrt(r["n"])))
    return {"mean_diff": r["mean_diff"], "se": se, "lower": r["lower"], "upper": r["upper"], "p": r["p"],
            "better_for": r["x_higher"], "n": r["n"]}


def main(args: argparse.Namespace) -> dict[str, Any]:
    if args.eval_seed in (1, 2, 3):
        raise SystemExit("sb3_train: --eval-seed must be held out (not a training seed 1-3)")
    torch.set_num_threads(max(1, args.threads))
    start = time.time()
    venv = VecMonitor(NativeVecEnv(args.env_id, args.num_envs, seeds=[1, 2, 3], reward="progress",
                                    probe_settle=args.probe_settle, threads=args.threads))
    model: PPO | SAC
    if args.algo == "ppo":
        model = PPO("MlpPolicy", venv, n_steps=64, batch_size=256, gamma=args.gamma, gae_lambda=0.95,
                    learning_rate=args.learning_rate, n_epochs=args.n_epochs, seed=args.seed, verbose=0,
                    policy_kwargs={"log_std_init": args.log_std_init})
    else:
        model = SAC("MlpPolicy", venv, gamma=args.gamma, train_freq=1, gradient_steps=args.gradient_steps,
                    learning_starts=2000, batch_size=256, buffer_size=200_000, learning_rate=args.learning_rate,
                    seed=args.seed, verbose=0)
        if args.init_alpha is not None:
            start_near(model, args.env_id, args.init_alpha)
    initial = copy.deepcopy(model.policy)
    model.learn(args.total_timesteps)
    trained_on = {seed for seed, _ in venv.venv.envs.learners()}
    assert trained_on <= {1, 2, 3}, f"sb3_train: trained on population seeds {trained_on}, not 1-3"
    train_s = time.time() - start
    ep = [e["r"] for e in model.ep_info_buffer]

    def net(policy: Any) -> Any:
        return lambda obs: policy.predict(obs, deterministic=True)[0]

    e, s, m, t = args.env_id, args.eval_seed, args.eval_learners, args.threads
    ppo = returns(e, net(model.policy), s, m, t)
    none, half, init = (returns(e, p, s, m, t) for p in (constant(e, 0.0), constant(e, 0.5), net(initial)))
    val = None
    if args.val_learners:
        v = [returns(e, p, 1, args.val_learners, t, 50_000) for p in (net(model.policy), constant(e, 0.0),
                                                                     constant(e, 0.5))]
        val = {"vs_no_help": compare(v[0], v[1]), "vs_constant_0.5": compare(v[0], v[2])}
    if args.save:
        model.save(args.save)
    return {
        "algo": args.algo, "env_id": e, "timesteps": model.num_timesteps, "train_seconds": round(train_s, 1),
        "train_return_last100": float(np.mean(ep)) if ep else None,
        "eval_seed": s, "eval_learners": m,
        "return_ppo": float(ppo.mean()), "return_no_help": float(none.mean()),
        "return_constant_0.5": float(half.mean()), "return_initial_net": float(init.mean()),
        "vs_no_help": compare(ppo, none), "vs_constant_0.5": compare(ppo, half),
        "vs_initial_net": compare(ppo, init),
        "validation_seed_1": val,
        "settings": {k: v for k, v in vars(args).items() if k not in ("env_id", "save")},
        "seconds": round(time.time() - start, 1),
    }


if __name__ == "__main__":
    print(json.dumps(main(parse_args())))
