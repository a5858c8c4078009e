"""JSON as the API reads it: every number finite.

Python's JSON parser accepts ``NaN``, ``Infinity`` and ``-Infinity``; a non-finite gain or
event value would then run (or fail far from its cause) and make the session's share
document unserialisable. Every JSON body, WebSocket command and share document goes through
:func:`loads_finite`, which refuses them naming the field (``overrides.controller.kp``).
What the lab writes goes through :func:`dumps_finite`, which never writes one."""

from __future__ import annotations

import json
import math
from typing import Any


class NonFiniteNumber(ValueError):
    def __init__(self, path: str, text: str):
        self.path = path
        super().__init__(f"{path or 'body'}: expected a finite number, got {text}")


class _Bad:
    def __init__(self, text: str):
        self.text = text


def _find(obj: Any, path: str) -> None:
    if isinstance(obj, _Bad):
        raise NonFiniteNumber(path, obj.text)
    if isinstance(obj, float) and not math.isfinite(obj):  # 1e999 parses to inf
        raise NonFiniteNumber(path, repr(obj))
    if isinstance(obj, dict):
        for k, v in obj.items():
            _find(v, f"{path}.{k}" if path else str(k))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            _find(v, f"{path}.{i}" if path else str(i))


def loads_finite(text: str | bytes) -> Any:
    """``json.loads``, refusing any non-finite number with :class:`NonFiniteNumber`."""
    obj = json.loads(text, parse_constant=_Bad)
    _find(obj, "")
    return obj


def _finite(obj: Any) -> Any:
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    return obj


def dumps_finite(obj: Any) -> str:
    """Compact JSON text of ``obj`` with every non-finite number written as ``null`` (strict
    JSON: ``NaN`` is not JSON, and a browser's parser refuses it)."""
    try:
        return json.dumps(obj, separators=(",", ":"), allow_nan=False)
    except ValueError:  # rare: a non-finite number somewhere; the walk costs only then
        return json.dumps(_finite(obj), separators=(",", ":"), allow_nan=False)
