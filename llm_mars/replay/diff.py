"""The first difference between two events, as a field path and both values."""
from __future__ import annotations

from typing import Any

_MISSING = object()


def first_difference(recorded: Any, derived: Any, path: str = "") -> tuple[str, Any, Any] | None:
    """(path, recorded value, derived value) of the first differing leaf, in field order; None if equal.

    Paths read like attribute access: ``pose.position.x``, ``ranges[12]``; a key present on one side only
    shows the other side as ``<missing>``.
    """
    if isinstance(recorded, dict) and isinstance(derived, dict):
        for key in list(recorded) + [k for k in derived if k not in recorded]:
            sub = f"{path}.{key}" if path else str(key)
            a, b = recorded.get(key, _MISSING), derived.get(key, _MISSING)
            if a is _MISSING or b is _MISSING:
                return sub, _show_missing(a), _show_missing(b)
            found = first_difference(a, b, sub)
            if found is not None:
                return found
        return None
    if isinstance(recorded, list) and isinstance(derived, list):
        for i, (a, b) in enumerate(zip(recorded, derived)):
            found = first_difference(a, b, f"{path}[{i}]")
            if found is not None:
                return found
        if len(recorded) != len(derived):
            return f"{path}.length" if path else "length", len(recorded), len(derived)
        return None
    if type(recorded) is not type(derived) or recorded != derived:
        return path or "<event>", recorded, derived
    return None


def _show_missing(value: Any) -> Any:
    return "<missing>" if value is _MISSING else value


def format_pair(a: Any, b: Any) -> tuple[str, str]:
    """Both values with just enough decimals to tell them apart (0.51234 vs 0.51230)."""
    if isinstance(a, float) and isinstance(b, float):
        for decimals in range(5, 18):
            sa, sb = f"{a:.{decimals}f}", f"{b:.{decimals}f}"
            if sa != sb:
                return sa, sb
        return repr(a), repr(b)
    return repr(a) if isinstance(a, str) else str(a), repr(b) if isinstance(b, str) else str(b)
