"""``python -m coachgym.distributed sweep|tune ...``: :func:`coachgym.distributed.sweep` and ``tune`` on Ray."""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
import time
from typing import TextIO

from coachgym import CoachgymError
from coachgym.distributed import sweep, tune


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m coachgym.distributed", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    for name, what in [("sweep", "a sweep, as `coachgym sweep`"), ("tune", "a tune, as `coachgym tune`")]:
        c = sub.add_parser(name, help=f"run {what} on a Ray cluster")
        c.add_argument("--config", metavar="FILE", help="config file (default: the embedded default config)")
        c.add_argument("--out", metavar="DIR", default="out", help="out dir (default: out)")
        c.add_argument("--address", metavar="ADDR", default="auto", help="Ray cluster address (default: auto)")
        c.add_argument("--node-ip-address", metavar="IP", help="this driver's address on the cluster's network")
        c.add_argument("--resume", action="store_true", help="continue an interrupted run in DIR")
        c.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
        if name == "tune":
            c.add_argument("--task", help="tune TASK's embedded default config (instead of --config)")
            c.add_argument("--seed", type=int, help="training seed, overriding the config's")
            c.add_argument("--threads", type=int, default=0, help="driver threads for the tune's sweeps")
    return p


def main(argv: list[str] | None = None) -> int:
    a = _parser().parse_args(argv)
    # Ray prints its workers' and raylets' lines on stdout; they go to stderr so stdout holds only the result.
    stdout = sys.stdout
    with contextlib.redirect_stdout(sys.stderr):
        return _run(a, stdout)


def _run(a: argparse.Namespace, stdout: TextIO) -> int:
    started = time.monotonic()
    try:
        if a.command == "sweep":
            r = sweep(a.config, a.out, a.address, a.resume, node_ip_address=a.node_ip_address)
            if a.json:
                print(json.dumps({"summary": r["summary"], "out": a.out, "files": r["files"]}), file=stdout)
            else:
                stdout.write(r["table"])
                print(
                    f"{r['summary']['learners'] * len(r['summary']['schedules'])} sessions in "
                    f"{time.monotonic() - started:.1f} s on Ray; tables and plots in {a.out}/ ({len(r['files'])} files)",
                    file=stdout,
                )
        else:
            if a.config is None and a.task is None:
                print("coachgym: error: tune needs --config FILE or --task TASK", file=sys.stderr)
                return 2
            report = tune(
                a.config,
                a.out,
                a.address,
                a.resume,
                task=a.task,
                seed=a.seed,
                threads=a.threads,
                node_ip_address=a.node_ip_address,
            )
            if a.json:
                print(json.dumps(report), file=stdout)
            else:
                print(
                    f"winner {report['winner']}; policy file {a.out}/{report['deploy']['policy_file']}; report "
                    f"{a.out}/report.json ({time.monotonic() - started:.1f} s on Ray)",
                    file=stdout,
                )
    except KeyboardInterrupt as e:
        print(f"coachgym: {e or 'interrupted; run the same command with --resume to continue'}", file=sys.stderr)
        return 130
    except (CoachgymError, ConnectionError, ValueError, OSError) as e:
        print(f"coachgym: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
