"""A sweep's results as a Parquet dataset read with pyarrow, and the chunk seam other drivers (Ray) build on."""

from __future__ import annotations

import numpy as np
import pyarrow as pa
import pyarrow.dataset as ds
import pyarrow.parquet as pq
from conftest import SHORT_LEN

import coachgym
from coachgym import _core

SEGMENTS = [{"kind": "unassisted", "trials": 5}, {"kind": "coached", "trials": 5}, {"kind": "test", "trials": 5}]
CONFIG = {
    "seed": 5,
    "learners": 5,
    "chunk": 2,
    "schedules": [
        {"name": "none", "task": "ball-return", "protocol": {"segments": SEGMENTS}, "policy": {"kind": "no-assist"}},
        {"name": "th-none", "task": "target-hitting", "protocol": {"segments": SEGMENTS},
         "policy": {"kind": "no-assist"}},
    ],
}


def test_pyarrow_reads_every_learner_and_trial_of_the_dataset(tmp_path):
    result = coachgym.sweep(CONFIG, out=tmp_path, threads=2)
    files = sorted(p.name for p in (tmp_path / "results").iterdir())
    assert files == [f"s{s:04d}-c{k:07d}.parquet" for s in range(2) for k in range(3)], "one file per chunk"
    table = ds.dataset(result["dataset"], format="parquet").to_table()
    assert table.num_rows == 2 * 5 * SHORT_LEN
    rows = table.to_pylist()
    for name in ("none", "th-none"):
        mine = [r for r in rows if r["schedule"] == name]
        assert sorted((r["learner"], r["trial"]) for r in mine) == [
            (lr, t) for lr in range(5) for t in range(SHORT_LEN)
        ], name
        assert {r["kind"] for r in mine} == {"unassisted", "coached", "test"}
    # The values are the sweep's own, a miss as null.
    arrays = result["schedules"][0]
    none = sorted((r for r in rows if r["schedule"] == "none"), key=lambda r: (r["learner"], r["trial"]))
    error = np.array([np.nan if r["error_m"] is None else r["error_m"] for r in none]).reshape(5, SHORT_LEN)
    np.testing.assert_array_equal(error, arrays["error_m"])
    np.testing.assert_array_equal([r["session_total_reward"] for r in none][::SHORT_LEN], arrays["total_reward"])
    # Measured values in single precision (the sweep's own numbers are those, widened), knobs as doubles.
    types = {f.name: f.type for f in table.schema}
    assert types["error_m"] == types["score"] == types["timing_error_s"] == pa.float32()
    assert types["alpha"] == types["c"] == types["session_total_reward"] == pa.float64()
    meta = pq.read_metadata(tmp_path / "results" / files[0]).metadata
    assert meta[b"coachgym.format"] == b"coachgym-sweep-dataset" and meta[b"coachgym.version"] == b"2"
    assert b'"seed":5' in meta[b"coachgym.config"]


def test_the_chunk_seam_rebuilds_the_sweep_from_chunks_computed_apart(tmp_path):
    whole = coachgym.sweep(CONFIG, out=tmp_path / "whole", threads=1, arrays=False)
    out = tmp_path / "apart"
    ids = [(s, k) for s in range(2) for k in range(3)]
    for s, k in reversed(ids):  # any order, as workers finish
        data = _core.sweep_chunk(CONFIG, s, k, threads=1)
        assert isinstance(data, bytes)
        assert _core.sweep_append(CONFIG, out, data) is True
        assert _core.sweep_append(CONFIG, out, data) is False, "a chunk saved twice is kept once"
        assert (out / "results" / f"s{s:04d}-c{k:07d}.parquet").read_bytes() == (
            tmp_path / "whole" / "results" / f"s{s:04d}-c{k:07d}.parquet"
        ).read_bytes()
    assert _core.sweep_done(CONFIG, out) == ids
    assert _core.sweep_summary(CONFIG, out) == whole["summary"]
