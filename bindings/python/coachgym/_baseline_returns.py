"""The published baseline returns (written by bindings/examples/baseline_returns.py; do not edit)."""

from typing import Any

TABLE: dict[str, Any] = {"seeds": [], "learners": 0, "returns": {}}
