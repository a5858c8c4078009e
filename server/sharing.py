"""Share links: the canonical JSON of (scenario document, variant, overrides, seed, event
timeline) and its content address.

Canonical JSON: keys sorted, no whitespace, UTF-8, numbers as Python prints them (integral
floats written as floats). The id is the first 20 hex digits of its SHA-256, so the same
content always gets the same id and different content (barring a 2⁻⁸⁰ collision) another."""

from __future__ import annotations

import hashlib
import json
from typing import Any


def canonical_json(obj: Any) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)


def share_id(canonical: str) -> str:
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()[:20]
