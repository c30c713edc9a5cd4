"""PPO on coachgym's native vector env, CleanRL style, in one file (JAX + optax, CPU).

    pip install jax jaxlib optax        # CPU wheels from PyPI, no CUDA
    python bindings/examples/ppo_jax.py --env-id coachgym/BallReturn-v0 --total-timesteps 200000

The algorithm is CleanRL's ``ppo_continuous_action`` (Huang et al. 2022): a Gaussian policy and a value
function, each a 64-64 tanh MLP, GAE, clipped surrogate, advantage normalisation, Adam with gradient clipping
and a linearly annealed learning rate. Two changes fit the coaching env: the policy loss counts only the
steps whose trial was coached (on unassisted and test trials the action is ignored, so its log-probability
carries no signal), and the default reward is ``"progress"`` (dense; its episode sum is the retention
objective plus a per-learner constant, see the env docs).

Training uses learners of population seeds 1, 2 and 3 only. The evaluation is held out: learners
``0..eval_learners`` of ``--eval-seed`` (default 11), the policy's mean action against no help
``(alpha, c) = (0, 1)``, the constant ``(0.5, 1)`` (the PV paper's method) and the untrained network, each on
the same learners (paired differences with their standard errors). Because the progress return is ``(P_0 - retention) /
error_ref`` with ``P_0`` fixed per learner, the paired return difference is the retention gain over no help
in units of ``error_ref``. Prints one JSON line with the result.
"""

from __future__ import annotations

import argparse
import json
import time
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np
import optax

import coachgym

TRAIN_SEEDS = (1, 2, 3)


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--env-id", default="coachgym/BallReturn-v0", choices=coachgym.ENV_IDS)
    p.add_argument("--reward", default="progress", help='env reward ("progress" or "retention")')
    p.add_argument("--assist-cost", type=float, default=0.0)
    p.add_argument("--probe-settle", type=int, default=coachgym.DEFAULT_PROBE_SETTLE,
                   help="practice trials before each progress probe (the env's probe_settle; 0: the old probe)")
    p.add_argument("--seed", type=int, default=1, help="seed of the network's initialisation and sampling")
    p.add_argument("--total-timesteps", type=int, default=200_000)
    p.add_argument("--num-envs", type=int, default=16)
    p.add_argument("--num-steps", type=int, default=64, help="steps per env per rollout")
    p.add_argument("--learning-rate", type=float, default=3e-4)
    p.add_argument("--anneal-lr", type=int, default=1)
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--gae-lambda", type=float, default=0.95)
    p.add_argument("--num-minibatches", type=int, default=4)
    p.add_argument("--update-epochs", type=int, default=10)
    p.add_argument("--clip-coef", type=float, default=0.2)
    p.add_argument("--ent-coef", type=float, default=0.0)
    p.add_argument("--vf-coef", type=float, default=0.5)
    p.add_argument("--max-grad-norm", type=float, default=0.5)
    p.add_argument("--init-log-std", type=float, default=-0.5)
    p.add_argument("--init-alpha", type=float, default=None,
                   help="start the policy's mean action at this alpha and --init-c (the actor's output bias is set "
                        "to that unit action; default: the untrained network's own output, the box's middle)")
    p.add_argument("--init-c", type=float, default=1.0, help="the starting mean c with --init-alpha")
    p.add_argument("--norm-reward", type=int, default=0,
                   help="scale rewards by the running SD of the discounted return (CleanRL's NormalizeReward)")
    p.add_argument("--population", default=None, help="a population file (default the task's embedded one)")
    p.add_argument("--threads", type=int, default=0, help="env threads (0: one per core)")
    p.add_argument("--eval-seed", type=int, default=11)
    p.add_argument("--eval-learners", type=int, default=64)
    p.add_argument("--val-learners", type=int, default=0,
                   help="also evaluate PPO against no help on learners 50000.. of seed 1 (in sample, not "
                        "trained on): the figure to choose settings by, leaving --eval-seed held out")
    return p.parse_args(argv)


# --- networks: plain pytrees of (W, b) -------------------------------------------------------------------


def mlp_init(key: jax.Array, sizes: list[int], last_scale: float) -> list[tuple[jax.Array, jax.Array]]:
    layers = []
    for i, (n_in, n_out) in enumerate(zip(sizes[:-1], sizes[1:])):
        key, k = jax.random.split(key)
        scale = last_scale if i == len(sizes) - 2 else float(np.sqrt(2.0))
        w = jax.nn.initializers.orthogonal(scale)(k, (n_in, n_out), jnp.float32)
        layers.append((w, jnp.zeros(n_out, jnp.float32)))
    return layers


def mlp(layers: list[tuple[jax.Array, jax.Array]], x: jax.Array) -> jax.Array:
    for w, b in layers[:-1]:
        x = jnp.tanh(x @ w + b)
    w, b = layers[-1]
    return x @ w + b


def init_params(key: jax.Array, obs_dim: int, act_dim: int, log_std: float) -> dict[str, Any]:
    ka, kc = jax.random.split(key)
    return {
        "actor": mlp_init(ka, [obs_dim, 64, 64, act_dim], 0.01),
        "critic": mlp_init(kc, [obs_dim, 64, 64, 1], 1.0),
        "log_std": jnp.full(act_dim, log_std, jnp.float32),
    }


def initial_params(args: argparse.Namespace, key: jax.Array) -> dict[str, Any]:
    """The untrained networks; with ``--init-alpha`` the actor's output bias is that start's unit action, so
    the policy's mean action is ``(init_alpha, init_c)`` plus a small term in the observation (last layer
    scaled 0.01)."""
    params = init_params(key, coachgym.OBS_DIM, 2, args.init_log_std)
    if args.init_alpha is not None:
        w, _ = params["actor"][-1]
        params["actor"][-1] = (w, jnp.asarray(unit_action(args, args.init_alpha, args.init_c), jnp.float32))
    return params


def log_prob(mean: jax.Array, log_std: jax.Array, a: jax.Array) -> jax.Array:
    z = (a - mean) / jnp.exp(log_std)
    return jnp.sum(-0.5 * z**2 - log_std - 0.5 * jnp.log(2 * jnp.pi), axis=-1)


@jax.jit
def act(params: dict[str, Any], obs: jax.Array, key: jax.Array) -> tuple[jax.Array, ...]:
    mean = mlp(params["actor"], obs)
    a = mean + jnp.exp(params["log_std"]) * jax.random.normal(key, mean.shape)
    value = mlp(params["critic"], obs)[:, 0]
    return a, log_prob(mean, params["log_std"], a), value


@jax.jit
def values(params: dict[str, Any], obs: jax.Array) -> jax.Array:
    return mlp(params["critic"], obs)[:, 0]


@jax.jit
def mean_action(params: dict[str, Any], obs: jax.Array) -> jax.Array:
    return jnp.clip(mlp(params["actor"], obs), -1.0, 1.0)


class Batch(NamedTuple):
    obs: jax.Array
    actions: jax.Array
    logp: jax.Array
    advantages: jax.Array
    returns: jax.Array
    coached: jax.Array


class RewardScaler:
    """CleanRL's ``NormalizeReward``: each reward divided by the running SD of its env's discounted return
    (Welford over every step of every env). The observations need no such scaling: they lie in ``[-1, 1]``."""

    def __init__(self, n: int, gamma: float) -> None:
        self.ret = np.zeros(n)
        self.gamma = gamma
        self.count, self.mean, self.m2 = 1e-4, 0.0, 0.0

    def __call__(self, r: np.ndarray, ended: np.ndarray) -> np.ndarray:
        self.ret = self.ret * self.gamma + r
        for x in self.ret:
            self.count += 1
            d = x - self.mean
            self.mean += d / self.count
            self.m2 += d * (x - self.mean)
        self.ret[ended] = 0.0
        return r / np.sqrt(self.m2 / self.count + 1e-8)


def gae(rewards, dones, vals, last_value, last_done, gamma, lam):  # type: ignore[no-untyped-def]
    """Generalised advantage estimates (CleanRL's loop, NumPy)."""
    T = rewards.shape[0]
    adv = np.zeros_like(rewards)
    last = 0.0
    for t in reversed(range(T)):
        next_nonterminal = 1.0 - (last_done if t == T - 1 else dones[t + 1])
        next_value = last_value if t == T - 1 else vals[t + 1]
        delta = rewards[t] + gamma * next_value * next_nonterminal - vals[t]
        last = delta + gamma * lam * next_nonterminal * last
        adv[t] = last
    return adv, adv + vals


def make_update(args: argparse.Namespace, tx: optax.GradientTransformation):  # type: ignore[no-untyped-def]
    def loss_fn(params: dict[str, Any], mb: Batch) -> tuple[jax.Array, dict[str, jax.Array]]:
        mean = mlp(params["actor"], mb.obs)
        new_logp = log_prob(mean, params["log_std"], mb.actions)
        ratio = jnp.exp(new_logp - mb.logp)
        w = mb.coached
        adv = mb.advantages
        mu = jnp.sum(adv * w) / jnp.maximum(w.sum(), 1.0)
        sd = jnp.sqrt(jnp.sum(w * (adv - mu) ** 2) / jnp.maximum(w.sum(), 1.0)) + 1e-8
        adv = (adv - mu) / sd
        pg = jnp.maximum(-adv * ratio, -adv * jnp.clip(ratio, 1 - args.clip_coef, 1 + args.clip_coef))
        pg_loss = jnp.sum(pg * w) / jnp.maximum(w.sum(), 1.0)
        v = mlp(params["critic"], mb.obs)[:, 0]
        v_loss = 0.5 * jnp.mean((v - mb.returns) ** 2)
        entropy = jnp.sum(params["log_std"] + 0.5 * jnp.log(2 * jnp.pi * jnp.e))
        loss = pg_loss - args.ent_coef * entropy + args.vf_coef * v_loss
        return loss, {"pg_loss": pg_loss, "v_loss": v_loss}

    @jax.jit
    def update(params, opt_state, mb):  # type: ignore[no-untyped-def]
        (loss, aux), grads = jax.value_and_grad(loss_fn, has_aux=True)(params, mb)
        updates, opt_state = tx.update(grads, opt_state, params)
        return optax.apply_updates(params, updates), opt_state, aux

    return update


def make_env(args: argparse.Namespace, num_envs: int, autoreset: str = "Disabled") -> coachgym.CoachVectorEnv:
    """The native vector env on ``[-1, 1]^2`` actions; training uses same-step autoreset (CleanRL's
    semantics: a ``terminated`` step returns the next episode's first observation)."""
    cls = coachgym.BallReturnVectorEnv if "BallReturn" in args.env_id else coachgym.TargetHittingVectorEnv
    return cls(
        num_envs,
        autoreset_mode=autoreset,
        unit_actions=True,
        reward=args.reward,
        assist_cost=args.assist_cost,
        probe_settle=args.probe_settle,
        threads=args.threads,
        population=args.population,
    )


def evaluate(
    args: argparse.Namespace, policy: Any, seed: int, learners: int, first: int = 0
) -> tuple[np.ndarray, np.ndarray, float]:
    """Episode returns and retention (mean test-trial error, m) of ``policy(obs) -> unit actions`` on learners
    ``first..first + learners`` of ``seed``, one episode each, and the mean alpha it gave on coached trials."""
    envs = make_env(args, learners)
    obs, _ = envs.reset(seed=[seed] * learners, options={"learner": list(range(first, first + learners))})
    total = np.zeros(learners)
    test_err: list[np.ndarray] = []
    alphas: list[np.ndarray] = []
    done = np.zeros(learners, bool)
    while not done.all():
        a = np.asarray(policy(obs), np.float64)
        obs, r, term, trunc, info = envs.step(a)
        coached = np.asarray(info.get("kind", np.full(learners, None))) == "coached"
        alphas.append((np.clip(a[coached, 0], -1.0, 1.0) + 1.0) / 2.0)
        total += r
        if "kind" in info and (info["kind"] == "test").all():
            miss = 0.5 if "BallReturn" in args.env_id else 1.0
            test_err.append(np.where(info["_error_m"], info["error_m"], miss))
        done |= term | trunc
    envs.close()
    coached_alpha = np.concatenate(alphas)
    return total, np.mean(test_err, axis=0), float(coached_alpha.mean()) if coached_alpha.size else float("nan")


def unit_action(args: argparse.Namespace, alpha: float, c: float) -> list[float]:
    """``(alpha, c)`` as the env's unit action in ``[-1, 1]^2``."""
    lo, hi = make_env(args, 1).core.c_range
    return [2.0 * alpha - 1.0, 2.0 * (c - lo) / (hi - lo) - 1.0]


def constant(args: argparse.Namespace, alpha: float, c: float = 1.0) -> Any:
    """The constant schedule ``(alpha, c)`` as unit actions (``alpha = 0, c = 1``: no help)."""
    unit = unit_action(args, alpha, c)
    return lambda obs: np.tile(unit, (obs.shape[0], 1))


def train(args: argparse.Namespace) -> dict[str, Any]:
    start = time.time()
    n, T = args.num_envs, args.num_steps
    batch = n * T
    iterations = max(1, args.total_timesteps // batch)
    mb_size = batch // args.num_minibatches
    key = jax.random.PRNGKey(args.seed)
    key, k = jax.random.split(key)
    params = initial_params(args, k)
    initial = params
    schedule = (
        optax.linear_schedule(args.learning_rate, 0.0, iterations * args.update_epochs * args.num_minibatches)
        if args.anneal_lr
        else args.learning_rate
    )
    tx = optax.chain(optax.clip_by_global_norm(args.max_grad_norm), optax.adam(schedule, eps=1e-5))
    opt_state = tx.init(params)
    update = make_update(args, tx)
    rng = np.random.default_rng(args.seed)

    envs = make_env(args, n, "SameStep")
    # Training learners: sub-env i runs seed TRAIN_SEEDS[i % 3], learners 100000 * (i // 3), +1 per episode.
    seeds = [TRAIN_SEEDS[i % len(TRAIN_SEEDS)] for i in range(n)]
    obs, _ = envs.reset(seed=seeds, options={"learner": [100_000 * (i // 3) for i in range(n)]})
    done = np.zeros(n, np.float32)
    scaler = RewardScaler(n, args.gamma)
    episode_returns: list[float] = []
    running = np.zeros(n)
    buf = {k: np.zeros((T, n) + s, np.float32) for k, s in
           [("obs", (coachgym.OBS_DIM,)), ("actions", (2,)), ("logp", ()), ("rewards", ()), ("dones", ()),
            ("values", ()), ("coached", ())]}
    for it in range(iterations):
        for t in range(T):
            key, k = jax.random.split(key)
            a, logp, v = act(params, jnp.asarray(obs), k)
            a = np.asarray(a)
            buf["obs"][t], buf["actions"][t], buf["logp"][t], buf["values"][t] = obs, a, logp, v
            buf["dones"][t] = done
            # The observation's next-trial kind says whether the action will be applied (see OBS_NAMES).
            obs, r, term, trunc, info = envs.step(np.clip(a, -1.0, 1.0).astype(np.float64))
            coached = np.asarray(info.get("kind", np.full(n, None))) == "coached"
            buf["coached"][t] = coached
            buf["rewards"][t] = scaler(r, term | trunc) if args.norm_reward else r
            running += r
            ended = term | trunc
            for i in np.flatnonzero(ended):
                episode_returns.append(float(running[i]))
                running[i] = 0.0
            done = ended.astype(np.float32)
        last_v = np.asarray(values(params, jnp.asarray(obs)))
        adv, ret = gae(buf["rewards"], buf["dones"], buf["values"], last_v, done, args.gamma, args.gae_lambda)
        flat = Batch(
            obs=buf["obs"].reshape(batch, -1), actions=buf["actions"].reshape(batch, -1),
            logp=buf["logp"].reshape(batch), advantages=adv.reshape(batch), returns=ret.reshape(batch),
            coached=buf["coached"].reshape(batch),
        )
        for _ in range(args.update_epochs):
            order = rng.permutation(batch)
            for s in range(0, batch - mb_size + 1, mb_size):
                idx = order[s : s + mb_size]
                mb = Batch(*(jnp.asarray(np.asarray(x)[idx]) for x in flat))
                params, opt_state, aux = update(params, opt_state, mb)
        if episode_returns and (it % 10 == 0 or it == iterations - 1):
            recent = np.mean(episode_returns[-20:])
            print(f"iter {it + 1}/{iterations} steps {(it + 1) * batch} episodes {len(episode_returns)} "
                  f"return(last 20) {recent:.4f} v_loss {float(aux['v_loss']):.4g}", flush=True)
    envs.close()

    def net(p: dict[str, Any]) -> Any:
        return lambda o: np.asarray(mean_action(p, jnp.asarray(o, jnp.float32)))

    ppo = net(params)
    seed, m = args.eval_seed, args.eval_learners
    ret_ppo, retention_ppo, alpha_ppo = evaluate(args, ppo, seed, m)
    ret_none, retention_none, _ = evaluate(args, constant(args, 0.0), seed, m)
    ret_half, _, _ = evaluate(args, constant(args, 0.5), seed, m)
    ret_init, _, alpha_init = evaluate(args, net(initial), seed, m)

    def paired(other: np.ndarray) -> tuple[float, float]:
        d = ret_ppo - other
        return float(d.mean()), float(d.std(ddof=1) / np.sqrt(len(d))) if len(d) > 1 else 0.0

    diff = ret_ppo - ret_none
    se = paired(ret_none)[1]
    val = val_half = None
    if args.val_learners:
        v_ppo, _, _ = evaluate(args, ppo, 1, args.val_learners, 50_000)
        v_none, _, _ = evaluate(args, constant(args, 0.0), 1, args.val_learners, 50_000)
        v_half, _, _ = evaluate(args, constant(args, 0.5), 1, args.val_learners, 50_000)
        d, d_half = v_ppo - v_none, v_half - v_none
        val = [float(d.mean()), float(d.std(ddof=1) / np.sqrt(len(d)))]
        val_half = [float(d_half.mean()), float(d_half.std(ddof=1) / np.sqrt(len(d_half)))]
    alpha = float((ppo(np.zeros((1, coachgym.OBS_DIM)))[0, 0] + 1) / 2)
    return {
        "env_id": args.env_id,
        "reward": args.reward,
        "probe_settle": args.probe_settle,
        "timesteps": iterations * batch,
        "train_episodes": len(episode_returns),
        "train_return_first20": float(np.mean(episode_returns[:20])) if episode_returns else None,
        "train_return_last20": float(np.mean(episode_returns[-20:])) if episode_returns else None,
        "eval_seed": args.eval_seed,
        "eval_learners": args.eval_learners,
        "eval_return_ppo": float(ret_ppo.mean()),
        "eval_return_no_help": float(ret_none.mean()),
        "paired_diff": float(diff.mean()),
        "paired_diff_se": se,
        "better_for_learners": int((diff > 0).sum()),
        "eval_return_constant_0.5": float(ret_half.mean()),
        "paired_diff_vs_constant_0.5": paired(ret_half),
        "eval_return_initial_net": float(ret_init.mean()),
        "paired_diff_vs_initial_net": paired(ret_init),
        "retention_ppo_m": float(retention_ppo.mean()),
        "retention_no_help_m": float(retention_none.mean()),
        "alpha_at_zero_obs": alpha,
        "mean_coached_alpha_ppo": alpha_ppo,
        "mean_coached_alpha_initial_net": alpha_init,
        "validation_diff_vs_no_help": val,
        "validation_constant_0.5_vs_no_help": val_half,
        "seconds": round(time.time() - start, 1),
    }


if __name__ == "__main__":
    print(json.dumps(train(parse_args())))
