"""Blackboards with BT.CPP v4 SubTree scoping.

Each SubTree instance gets its own blackboard whose entries are private unless remapped
to the parent (``goal="{move_goal}"``) or, with ``_autoremap``, looked up in the parent by
the same name (keys starting with '_' stay private, as in BT.CPP). ``@key`` always means
the root blackboard. No global blackboard: every tree gets the one it is given.
"""
from __future__ import annotations

from typing import Any, Iterator

from .errors import BlackboardError

_MISSING = object()


class Blackboard:
    __slots__ = ("_entries", "parent", "remap", "autoremap", "_root")

    def __init__(self, parent: Blackboard | None = None, remap: dict[str, str] | None = None,
                 autoremap: bool = False) -> None:
        self._entries: dict[str, Any] = {}
        self.parent = parent
        self.remap: dict[str, str] = dict(remap or {})
        self.autoremap = autoremap
        self._root: Blackboard = self if parent is None else parent._root

    @property
    def root(self) -> Blackboard:
        return self._root

    def _owner(self, key: str, creating: bool) -> tuple[Blackboard, str]:
        """The blackboard and key an access to ``key`` lands on."""
        bb: Blackboard = self
        while True:
            if key.startswith("@"):
                return bb._root, key[1:]
            if key in bb._entries:
                return bb, key
            parent = bb.parent
            if parent is None:
                return bb, key
            mapped = bb.remap.get(key)
            if mapped is not None:
                bb, key = parent, mapped
                continue
            if bb.autoremap and not key.startswith("_"):
                if creating or parent.has(key):
                    bb = parent
                    continue
            return bb, key

    def get(self, key: str, default: Any = _MISSING) -> Any:
        entries = self._entries
        if key in entries:  # the common case, without the walk
            return entries[key]
        bb, k = self._owner(key, creating=False)
        value = bb._entries.get(k, _MISSING)
        if value is _MISSING:
            if default is _MISSING:
                raise BlackboardError(f"blackboard entry '{key}' does not exist")
            return default
        return value

    def set(self, key: str, value: Any) -> None:
        if key in self._entries:
            self._entries[key] = value
            return
        bb, k = self._owner(key, creating=True)
        bb._entries[k] = value

    def has(self, key: str) -> bool:
        bb, k = self._owner(key, creating=False)
        return k in bb._entries

    def unset(self, key: str) -> None:
        bb, k = self._owner(key, creating=False)
        bb._entries.pop(k, None)

    def __getitem__(self, key: str) -> Any:
        return self.get(key)

    def __setitem__(self, key: str, value: Any) -> None:
        self.set(key, value)

    def __contains__(self, key: str) -> bool:
        return self.has(key)

    def keys(self) -> Iterator[str]:
        """Keys stored in this blackboard itself (not the parent's)."""
        return iter(list(self._entries))

    def as_dict(self) -> dict[str, Any]:
        return dict(self._entries)
