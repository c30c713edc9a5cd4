"""coachgym.bench: the `coachgym bench` measurement through the Python package."""

from __future__ import annotations

import pytest

import coachgym


def test_bench_counts_the_protocols_trials_and_the_same_ticks_every_time():
    a = coachgym.bench("ball-return", sessions=1, threads=1)
    b = coachgym.bench("ball-return", sessions=1, threads=1)
    trials = sum(n for _, n in coachgym._core.paper_protocol("ball-return"))
    assert a["task"] == "ball-return" and a["threads"] == 1 and a["sessions"] == 1
    assert a["trials"] == trials
    assert a["ticks"] == b["ticks"] > 100 * trials  # about 450 ticks a trial, the same sessions each call
    assert a["ticks_per_s"] == pytest.approx(a["ticks"] / a["seconds"])


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [({"task": "tennis"}, "task"), ({"task": "ball-return", "sessions": 0}, "sessions = 0")],
)
def test_bench_refuses_bad_arguments_naming_them(kwargs, message):
    with pytest.raises(ValueError, match=message):
        coachgym.bench(**kwargs)
