"""The short version of bindings/examples/train_coach.py: trains, compares with baselines, saves a policy."""

from __future__ import annotations

import json

import numpy as np
from conftest import load_example

import coachgym


def test_short_training_run_saves_a_loadable_mlp_policy(tmp_path):
    module = load_example("train_coach")
    out = tmp_path / "coach.json"
    result = module.main(["--short", "--hidden", "3", "--out", str(out), "--threads", "2"])
    assert len(result["history"]) == 2
    assert set(result["rows"]) >= {"no-assist", "constant alpha=0.5 (PV paper)", "trained (CMA-ES)"}
    for row in result["rows"].values():
        assert 0.0 < row["retention_m"] < 1.0 and np.isfinite(row["improvement_m"])
    names = {c["baseline"] for c in result["comparisons"]}
    assert names == set(result["rows"]) - {"trained (CMA-ES)"}
    for c in result["comparisons"]:
        assert c["lower_m"] <= c["mean_diff_m"] <= c["upper_m"] and 0.0 <= c["p_bonferroni"] <= 1.0
        assert c["verdict"] in {"trained retains better", "trained retains WORSE", "no significant difference",
                                "identical on every learner"}
    policy = coachgym.PolicyFile.load(out)
    assert policy.kind == "mlp" and policy.task == "ball-return"
    layers = json.loads(out.read_text())["policy"]["layers"]
    assert [np.array(l["weights"]).shape for l in layers] == [(3, 12), (2, 3)]
