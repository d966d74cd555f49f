"""What the commands print: strict JSON (finite numbers only) and the check behind it."""
from __future__ import annotations

import json
import math


def nonfinite_paths(data, path: str = "") -> list[str]:
    """Where ``data`` (dicts, lists, numbers) holds NaN or an infinity, as ``key[i]...`` paths."""
    if isinstance(data, dict):
        return [p for k, v in data.items() for p in nonfinite_paths(v, f"{path}.{k}" if path else str(k))]
    if isinstance(data, (list, tuple)):
        return [p for i, v in enumerate(data) for p in nonfinite_paths(v, f"{path}[{i}]")]
    if isinstance(data, float) and not math.isfinite(data):
        return [path or "value"]
    return []


def strict_json(data) -> str:
    """``data`` as indented, valid JSON (``allow_nan=False``); ValueError naming a non-finite entry."""
    bad = nonfinite_paths(data)
    if bad:
        raise ValueError(f"{bad[0]}: the result is not a finite number; nothing printed")
    return json.dumps(data, indent=2, allow_nan=False)
