"""Measures every baseline's mean episode return per environment and reward mode, and publishes the table.

    python bindings/examples/baseline_returns.py [--learners 100] [--seeds 1 2 3] [--check-seeds 11 22 33]
        [--modes retention progress]

Runs each default-sweep baseline (``coachgym sweep --print-default``) on novice learners ``0..learners`` of
each seed, one paper-protocol session each, under every reward mode; writes the table the package ships
(``bindings/python/coachgym/_baseline_returns.py``: each env's ``reward_threshold`` is its best baseline's
mean under the default reward) and prints it as Markdown, with the same measure on the out-of-sample seeds
beside it (``--check-seeds``; not used for the thresholds). ``--modes`` recomputes only those reward modes and
keeps the others' rows from the published table (which must have the same seeds, learners and
``--probe-settle``).
"""

from __future__ import annotations

import argparse
import pathlib
import pprint
import time

from coachgym import DEFAULT_PROBE_SETTLE
from coachgym.scores import _TASKS, TABLE as PUBLISHED, baseline_returns

MODES = ["retention", "progress"]
OUT = pathlib.Path(__file__).resolve().parents[1] / "python" / "coachgym" / "_baseline_returns.py"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--learners", type=int, default=100, help="learners per seed (default 100)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3], help="population seeds (1 2 3)")
    ap.add_argument("--check-seeds", type=int, nargs="*", default=[11, 22, 33], help="out of sample")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--no-write", action="store_true", help="print only")
    ap.add_argument("--modes", nargs="+", choices=MODES, default=MODES, help="reward modes to recompute")
    ap.add_argument("--probe-settle", type=int, default=DEFAULT_PROBE_SETTLE, help="the progress rows' probe_settle")
    a = ap.parse_args()
    kept = [m for m in MODES if m not in a.modes]
    published = (PUBLISHED["seeds"], PUBLISHED["learners"], PUBLISHED.get("probe_settle", 0))
    if kept and published != (a.seeds, a.learners, a.probe_settle):
        ap.error(f"--modes: the published table has seeds {published[0]}, learners {published[1]} and "
                 f"probe_settle {published[2]}; recompute every mode for other ones")
    start = time.time()
    table: dict = {"seeds": a.seeds, "learners": a.learners, "probe_settle": a.probe_settle, "returns": {}}
    lines = [
        f"| env | reward | baseline | seeds {' '.join(map(str, a.seeds))}: mean ± SE "
        f"| seeds {' '.join(map(str, a.check_seeds))}: mean ± SE |",
        "|---|---|---|---|---|",
    ]
    for env_id in _TASKS:
        table["returns"][env_id] = {}
        for mode in MODES:
            if mode not in a.modes:
                table["returns"][env_id][mode] = PUBLISHED["returns"][env_id][mode]
                continue
            run = {"learners": a.learners, "reward": mode, "probe_settle": a.probe_settle, "threads": a.threads}
            rows = baseline_returns(env_id, seeds=a.seeds, **run)
            check = (
                baseline_returns(env_id, seeds=a.check_seeds, **run)
                if a.check_seeds
                else [None] * len(rows)
            )
            table["returns"][env_id][mode] = [{k: r[k] for k in ("name", "mean", "se", "episodes")} for r in rows]
            best = max(r["mean"] for r in rows)
            for r, c in zip(rows, check):
                mark = " **best**" if r["mean"] == best else ""
                out = f"{c['mean']:.4f} ± {c['se']:.4f}" if c else "-"
                lines.append(
                    f"| {env_id.split('/')[1]} | {mode} | {r['name']}{mark} | {r['mean']:.4f} ± {r['se']:.4f} | {out} |"
                )
    print("\n".join(lines))
    print(f"\n{a.learners} learners per seed; {time.time() - start:.0f} s")
    if not a.no_write:
        OUT.write_text(
            '"""The published baseline returns (written by bindings/examples/baseline_returns.py; do not edit)."""\n\n'
            "from typing import Any\n\n"
            f"TABLE: dict[str, Any] = {pprint.pformat(table, width=110, sort_dicts=False)}\n"
        )
        print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
