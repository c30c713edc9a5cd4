"""Where in an episode a constant schedule's return differs from no help's: the paired difference of the dense
progress reward summed over each phase of the protocol (unassisted, coached, test), on the same learners.

    python bindings/examples/reward_by_phase.py --env-id coachgym/BallReturn-v0 --alpha 0.5

A policy-gradient agent credits a coached decision with the rewards of the next ``1 / (1 - gamma)`` trials or
so. If help costs reward while it is given and pays only in the test trials, that agent sees the cost and not
the gain. The episode's sum is the retention gain over no help in units of ``error_ref``, whatever the split.
Prints one JSON line: the per-phase sums (mean and standard error over learners), the episode sum, and the
largest and smallest running sum within the test phase.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

import coachgym


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--env-id", default="coachgym/BallReturn-v0", choices=coachgym.ENV_IDS)
    p.add_argument("--alpha", type=float, default=0.5, help="the constant schedule's alpha on coached trials")
    p.add_argument("--c", type=float, default=1.0, help="the constant schedule's time scale c")
    p.add_argument("--seed", type=int, default=11, help="population seed of the learners")
    p.add_argument("--learners", type=int, default=64, help="learners 0..N of --seed")
    p.add_argument("--threads", type=int, default=0, help="env threads (0: one per core)")
    p.add_argument("--probe-settle", type=int, default=coachgym.DEFAULT_PROBE_SETTLE, help="the env's probe_settle (0: the old probe)")
    return p.parse_args(argv)


def rollout(args: argparse.Namespace, alpha: float, c: float) -> tuple[np.ndarray, list[str]]:
    """Per-step rewards (steps x learners) of the constant ``(alpha, c)`` and each step's trial kind."""
    cls = coachgym.BallReturnVectorEnv if "BallReturn" in args.env_id else coachgym.TargetHittingVectorEnv
    n = args.learners
    envs = cls(n, reward="progress", probe_settle=args.probe_settle, threads=args.threads)
    envs.reset(seed=[args.seed] * n, options={"learner": list(range(n))})
    action = np.tile([alpha, c], (n, 1))
    rewards, kinds = [], []
    done = np.zeros(n, bool)
    while not done.all():
        _, r, term, trunc, info = envs.step(action)
        rewards.append(r)
        kinds.append(str(info["kind"][0]))
        done |= term | trunc
    envs.close()
    return np.asarray(rewards), kinds


def by_phase(args: argparse.Namespace) -> dict[str, object]:
    schedule, kinds = rollout(args, args.alpha, args.c)
    none, _ = rollout(args, 0.0, 1.0)
    d = schedule - none
    n = d.shape[1]

    def mean_se(x: np.ndarray) -> list[float]:
        return [float(x.mean()), float(x.std(ddof=1) / np.sqrt(n)) if n > 1 else 0.0]

    phases = {k: mean_se(d[[i for i, kind in enumerate(kinds) if kind == k]].sum(axis=0))
              for k in dict.fromkeys(kinds)}
    test = [i for i, kind in enumerate(kinds) if kind == "test"]
    running = d.cumsum(axis=0).mean(axis=1)[test]
    return {
        "env_id": args.env_id,
        "alpha": args.alpha,
        "c": args.c,
        "seed": args.seed,
        "learners": n,
        "probe_settle": args.probe_settle,
        "phase_sums_vs_no_help": phases,
        "episode_sum_vs_no_help": mean_se(d.sum(axis=0)),
        "test_phase_running_sum_range": [float(running.min()), float(running.max())],
    }


if __name__ == "__main__":
    print(json.dumps(by_phase(parse_args())))
