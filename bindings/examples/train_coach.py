"""Train a coaching policy with CMA-ES on the native vector env, compare it with the baselines, save it.

The policy is an MLP in the Rust policy format (``PolicySpec::Mlp``: 12 observations in, ``tanh`` hidden
layers, two outputs mapped by a logistic to ``alpha`` in [0, 1] and ``c`` in [c_min, c_max]); ``--hidden 0``
makes it linear. CMA-ES (the ``cma`` package) maximises the mean session return over a fixed set of training
learners (common random numbers: every candidate meets the same learners). Then the trained policy and the
baselines are evaluated on held-out learners (another seed, 200 by default) by the same Rust rollouts, on
retention: the mean error of the test trials (a miss counts as ``--miss-error`` m, the environment's default
0.5 m). Every policy meets the same held-out learners, so the trained policy is compared with each baseline by
a paired test (``coachgym.paired``: the mean difference with its 95% interval and the Wilcoxon signed-rank p,
Bonferroni-corrected over the baselines), and the verdict says plainly whether it beat each one.

    python bindings/examples/train_coach.py --generations 15 --out trained-coach.json

``--short`` runs a tiny version (15-trial protocol, 2 generations) in a few seconds; the tests use it.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import dataclass
from pathlib import Path

import cma
import gymnasium as gym
import numpy as np

import coachgym

SHORT_PROTOCOL = [("unassisted", 5), ("coached", 5), ("test", 5)]
TRAINED = "trained (CMA-ES)"


@dataclass(frozen=True)
class Shapes:
    """Layer sizes of the MLP, input first."""

    sizes: tuple[int, ...]

    @property
    def count(self) -> int:
        return sum((a + 1) * b for a, b in zip(self.sizes[:-1], self.sizes[1:], strict=True))

    def layers(self, theta: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
        out, k = [], 0
        for a, b in zip(self.sizes[:-1], self.sizes[1:], strict=True):
            w = theta[k : k + a * b].reshape(b, a)
            k += a * b
            out.append((w, theta[k : k + b]))
            k += b
        return out


def session_returns(
    envs: coachgym.CoachVectorEnv, layers, seed: int, c_range: tuple[float, float]
) -> np.ndarray:
    """Total reward of one session per sub-environment, the MLP acting on every trial."""
    obs, _ = envs.reset(seed=seed)
    total = np.zeros(envs.num_envs)
    done = np.zeros(envs.num_envs, dtype=bool)
    while not done.all():
        actions = coachgym.mlp_actions(layers, obs, c_range)
        obs, reward, terminated, truncated, _ = envs.step(actions)
        total += np.where(done, 0.0, reward)
        done |= terminated | truncated
    return total


def retention(result: dict, miss_error_m: float) -> np.ndarray:
    """Mean test-trial error per learner (m), a miss counting as ``miss_error_m``."""
    test = np.array([k == "test" for k in result["kind"]])
    err = np.where(np.isnan(result["error_m"]), miss_error_m, result["error_m"])
    return err[:, test].mean(axis=1)


def baseline_error(result: dict, miss_error_m: float) -> np.ndarray:
    """Mean error of the first unassisted segment per learner (m)."""
    kinds = result["kind"]
    first = 0
    while first < len(kinds) and kinds[first] == "unassisted":
        first += 1
    err = np.where(np.isnan(result["error_m"]), miss_error_m, result["error_m"])
    return err[:, :first].mean(axis=1)


def baselines(task: str) -> dict[str, coachgym.PolicyFile]:
    """The baselines compared against (the PV paper's fixed guidance among them)."""
    specs = {
        "no-assist": {"kind": "no-assist"},
        "constant alpha=0.5 (PV paper)": {"kind": "constant", "alpha": 0.5, "c": 1.0},
        "fading 1 -> 0 (linear)": {
            "kind": "fading",
            "alpha_start": 1.0,
            "alpha_end": 0.0,
            "fade": {"shape": "linear"},
            "c": 1.0,
        },
        "slowed c=0.75": {"kind": "constant", "alpha": 0.0, "c": 0.75},
    }
    return {name: coachgym.PolicyFile(task, name, spec) for name, spec in specs.items()}


def main(argv: list[str] | None = None) -> dict:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--env", default="coachgym/BallReturn-v0", help="registered environment id")
    p.add_argument("--hidden", type=int, default=4, help="hidden units (0: linear policy)")
    p.add_argument("--generations", type=int, default=15)
    p.add_argument("--popsize", type=int, default=8)
    p.add_argument("--sigma", type=float, default=0.5, help="CMA-ES initial step size")
    p.add_argument("--learners", type=int, default=32, help="training learners per candidate")
    p.add_argument("--eval-learners", type=int, default=200, help="held-out learners for the comparison")
    p.add_argument("--seed", type=int, default=0, help="training learners are seeds seed..seed+learners-1")
    p.add_argument("--eval-seed", type=int, default=10_000, help="held-out learners' seed")
    p.add_argument("--miss-error", type=float, default=0.5, help="error a miss counts as, m")
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--short", action="store_true", help="tiny run (15-trial protocol) for tests")
    p.add_argument("--out", type=Path, default=Path("trained-coach.json"))
    args = p.parse_args(argv)

    protocol = SHORT_PROTOCOL if args.short else None
    if args.short:
        args.generations, args.popsize = min(args.generations, 2), min(args.popsize, 4)
        args.learners, args.eval_learners = min(args.learners, 4), min(args.eval_learners, 8)
    env_kwargs = {} if protocol is None else {"protocol": protocol}
    envs = gym.make_vec(
        args.env,
        num_envs=args.learners,
        vectorization_mode="vector_entry_point",
        threads=args.threads,
        **env_kwargs,
    ).unwrapped
    task = envs.task
    c_range = envs.core.c_range
    shapes = Shapes((coachgym.OBS_DIM, args.hidden, 2) if args.hidden > 0 else (coachgym.OBS_DIM, 2))

    es = cma.CMAEvolutionStrategy(
        np.zeros(shapes.count),
        args.sigma,
        {"popsize": args.popsize, "seed": args.seed + 1, "verbose": -9},
    )
    start = time.perf_counter()
    history = []
    for g in range(args.generations):
        candidates = es.ask()
        fitness = [
            -float(session_returns(envs, shapes.layers(np.asarray(x)), args.seed, c_range).mean())
            for x in candidates
        ]
        es.tell(candidates, fitness)
        history.append(-min(fitness))
        print(f"generation {g + 1:3d}: best mean return {-min(fitness):+.4f}, "
              f"mean {-np.mean(fitness):+.4f}")
    elapsed = time.perf_counter() - start
    best = shapes.layers(np.asarray(es.result.xbest))

    trained = coachgym.PolicyFile(task, f"cma-es mlp {shapes.sizes}", coachgym.mlp_policy(best))
    trained.save(args.out)
    reloaded = coachgym.PolicyFile.load(args.out)
    assert reloaded == trained

    rows, per_learner = {}, {}
    for name, policy in {**baselines(task), TRAINED: reloaded}.items():
        r = coachgym.rollouts(policy, args.eval_learners, seed=args.eval_seed, protocol=protocol,
                              threads=args.threads)
        ret = retention(r, args.miss_error)
        base = baseline_error(r, args.miss_error)
        per_learner[name] = ret
        rows[name] = {
            "retention_m": float(ret.mean()),
            "retention_se_m": float(ret.std(ddof=1) / np.sqrt(len(ret))) if len(ret) > 1 else 0.0,
            "improvement_m": float((base - ret).mean()),
            "mean_return": float(r["total_reward"].mean()),
        }
    print(f"\n{args.eval_learners} held-out learners (seed {args.eval_seed}); training took {elapsed:.1f} s")
    print(f"{'policy':32s} {'retention (m)':>16s} {'improvement (m)':>16s} {'return':>8s}")
    for name, row in rows.items():
        print(f"{name:32s} {row['retention_m']:9.4f} +- {row['retention_se_m']:.4f} "
              f"{row['improvement_m']:16.4f} {row['mean_return']:8.3f}")
    comparisons = compare(per_learner)
    print(f"\n{TRAINED} minus each baseline, paired over the same learners (negative: trained retains better)")
    for c in comparisons:
        print(f"  vs {c['baseline']:30s} {c['mean_diff_m']:+.4f} m [{c['lower_m']:+.4f}, {c['upper_m']:+.4f}]"
              f"  p = {c['p_bonferroni']:.3g}  better for {c['trained_better']}/{c['n']}  -> {c['verdict']}")
    print(f"\nsaved {args.out}")
    return {"history": history, "rows": rows, "comparisons": comparisons, "policy": str(args.out),
            "elapsed_s": elapsed, "task": task, "spec": json.loads(reloaded.to_json())}


def compare(per_learner: dict[str, np.ndarray]) -> list[dict]:
    """The trained policy against each baseline: paired difference of retention (trained minus baseline, m),
    its 95% interval, the Wilcoxon signed-rank p with Bonferroni correction, and a plain verdict."""
    trained = per_learner[TRAINED]
    others = [name for name in per_learner if name != TRAINED]
    out = []
    for name in others:
        if np.array_equal(trained, per_learner[name]):
            out.append({"baseline": name, "n": len(trained), "mean_diff_m": 0.0, "lower_m": 0.0,
                        "upper_m": 0.0, "p_bonferroni": 1.0, "trained_better": 0,
                        "verdict": "identical on every learner"})
            continue
        r = coachgym.paired(trained.tolist(), per_learner[name].tolist())
        p = min(1.0, r["p"] * len(others))
        if r["mean_diff"] < 0 and p < 0.05:
            verdict = "trained retains better"
        elif r["mean_diff"] > 0 and p < 0.05:
            verdict = "trained retains WORSE"
        else:
            verdict = "no significant difference"
        out.append({"baseline": name, "n": r["n"], "mean_diff_m": r["mean_diff"], "lower_m": r["lower"],
                    "upper_m": r["upper"], "p_bonferroni": p, "trained_better": r["x_lower"],
                    "verdict": verdict})
    return out


if __name__ == "__main__":
    main()
