"""Ticks per second per core of coachgym's ball return against a NumPy version of its tick pipeline.

coachgym side: ``coachgym.bench("ball-return", sessions, threads=1)``, the figure ``coachgym bench`` prints:
whole sessions of the PV paper's protocol at tick fidelity (alpha = 0.5 on coached trials), every tick doing
the learner's own plan, the reaching and hitting splines, the hand impedance and the robot arm besides the
pipeline below.

NumPy side: a simplified ball-return tick, vectorised over a batch of trials (one array lane per trial),
single-threaded as NumPy's element-wise operations are:
1 mm camera noise on the exact parabola; the 41-point moving average (ring buffer, running sum) and the
PV Eq. 2 velocity; PV Eqs. 3-4 (gravity prediction, complementary correction) with the 20 ms latency
compensation; PV Eqs. 5-10 (hit time and place, contact velocities); the hitting instruction (PV Eqs. 11-13);
the PV Eq. 15 blend; the PV Eq. 16 force law; and a point-mass stylus under the force, a spring-damper hand
and the x12.5 teleoperation. Every lane runs the same number of ticks (no contact events).

    python bindings/benches/tick_vs_numpy.py              # batches 4096 and 256, 8 sessions
    python bindings/benches/tick_vs_numpy.py --batches 4096 --sessions 32 --repeats 5

Prints ticks/s of each (median of ``--repeats`` interleaved runs) and the ratio coachgym / NumPy.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import coachgym

G = 9.81  # m/s^2 (c = 1)
DT = 1e-3  # s
WINDOW = 41
K = np.array([0.01, 0.15])  # PV Eq. 3 gains (k_x, k_y)
NOISE_M = 1e-3
Y_H = 0.9  # hit height, m
HIT_S = 0.2  # hitting duration, s
E_V, E_H = 0.8, 0.6  # restitution (vertical, horizontal)
ALPHA = 0.5
D_SAT, F_PEAK = 0.96, 3.3  # PV Eq. 16
SCALE = 12.5  # teleoperation
HOME = np.array([0.5, 0.9])  # racket home, m
MASS, K_H, B_H = 0.599, 135.0, 6.95  # hand + stylus: kg, N/m, N s/m (damping: hand + device)


def numpy_ticks(batch: int, ticks: int, seed: int = 0) -> tuple[float, int]:
    """Seconds for ``ticks`` ticks of ``batch`` trials, and the ticks run (batch * ticks)."""
    rng = np.random.default_rng(seed)
    fall_x = rng.choice([0.45, 0.55], batch)
    target = np.stack([rng.choice([0.3, 0.7], batch), rng.choice([1.2, 1.6], batch)], axis=1)
    y0 = 1.9
    buf = np.zeros((WINDOW, batch, 2))
    total = np.zeros((batch, 2))
    prev_avg = np.zeros((batch, 2))
    v_bar = np.zeros((batch, 2))
    x = np.zeros((batch, 2))  # stylus position, device frame
    v = np.zeros((batch, 2))
    rise = target[:, 1] - Y_H
    v_check_y = np.sqrt(2.0 * G * rise)
    x_gain = np.sqrt(G / (2.0 * rise))
    lag_p, bias = 20 * DT, 0.5 * G * 140.0 * DT * DT
    start = time.perf_counter()
    for n in range(ticks):
        t = n * DT
        ball = np.stack([fall_x, np.full(batch, y0 - 0.5 * G * t * t)], axis=1)
        z = ball + rng.normal(0.0, NOISE_M, (batch, 2))  # camera
        slot = n % WINDOW
        total += z - buf[slot]  # 41-point average (running sum)
        buf[slot] = z
        avg = total / WINDOW
        v_tilde = (avg - prev_avg) / DT  # PV Eq. 2
        prev_avg = avg
        v_b = v_bar.copy()
        v_b[:, 1] -= G * DT  # PV Eq. 4
        v_bar = (1.0 - K) * v_b + K * v_tilde  # PV Eq. 3
        # latency compensation: back 20 ms with the curvature bias, then ballistically to t
        p_y = avg[:, 1] + bias + (v_b[:, 1] - 0.5 * G * DT) * lag_p - 0.5 * G * lag_p * lag_p
        v_y = v_b[:, 1] - 0.5 * G * DT - G * lag_p
        # PV Eqs. 5-10
        disc = np.maximum(v_y * v_y + 2.0 * G * (p_y - Y_H), 0.0)
        dt2 = (v_y + np.sqrt(disc)) / G
        t_2 = t + dt2
        x_h = avg[:, 0] + v_b[:, 0] * dt2
        v_hat_y = v_y - G * dt2
        v_check_x = (target[:, 0] - x_h) * x_gain
        v_r2 = np.stack(
            [(v_check_x - E_H * v_b[:, 0]) / (1.0 - E_H), (v_check_y + E_V * v_hat_y) / (1.0 + E_V)], axis=1
        )
        # hitting instruction (PV Eqs. 11-13): p_bar = p_h - v_r2 T / 2, then the exact integral of the spline
        u = np.clip((t - (t_2 - HIT_S)) / HIT_S, 0.0, 1.0)
        w = HIT_S * (u**3 - 0.5 * u**4) - 0.5 * HIT_S
        p_i = np.stack([x_h, np.full(batch, Y_H)], axis=1) + v_r2 * w[:, None]
        # PV Eq. 15 blend and PV Eq. 16 force law
        p_r = HOME + SCALE * x
        gap = ALPHA * (p_i - p_r)
        uu = np.minimum(np.abs(gap) / D_SAT, 1.0)
        f = np.copysign(F_PEAK * (1.5 * uu - 0.5 * uu**3), gap)
        # point-mass stylus held by a spring-damper hand (semi-implicit Euler)
        a = (f - K_H * x - B_H * v) / MASS
        v += a * DT
        x += v * DT
    return time.perf_counter() - start, batch * ticks


def coachgym_ticks(sessions: int) -> tuple[float, int]:
    """Seconds and ticks of ``sessions`` ball-return sessions on one thread (``coachgym bench``)."""
    fig = coachgym.bench("ball-return", sessions=sessions, threads=1)
    return fig["seconds"], fig["ticks"]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--batches", type=int, nargs="+", default=[4096, 256], help="NumPy batch sizes (trials)")
    p.add_argument("--ticks", type=int, default=600, help="NumPy ticks per batch (a fall is about 450-600)")
    p.add_argument("--sessions", type=int, default=8, help="coachgym sessions per measurement")
    p.add_argument("--repeats", type=int, default=3)
    args = p.parse_args()
    rates: dict[str, list[float]] = {"coachgym": []} | {f"numpy {b}": [] for b in args.batches}
    for _ in range(args.repeats):  # interleaved, so load from elsewhere hits every side alike
        s, n = coachgym_ticks(args.sessions)
        rates["coachgym"].append(n / s)
        for b in args.batches:
            s, n = numpy_ticks(b, args.ticks)
            rates[f"numpy {b}"].append(n / s)
    med = {k: statistics.median(v) for k, v in rates.items()}
    ours = med["coachgym"]
    print(f"ball-return tick, one core, median of {args.repeats}")
    print(f"{'implementation':<34} {'ticks/s':>14} {'coachgym / it':>14}")
    print(f"{'coachgym (full tick, sessions)':<34} {ours:>14,.0f} {1.0:>14.2f}")
    for b in args.batches:
        label = f"NumPy pipeline, batch {b}"
        print(f"{label:<34} {med[f'numpy {b}']:>14,.0f} {ours / med[f'numpy {b}']:>14.2f}")


if __name__ == "__main__":
    main()
