"""Package namespaces that import their modules on first use (PEP 562).

``llm-mars ask`` is a fresh process with a 1 s budget; a package ``__init__`` that
imports every module (the MCAP writer and recovery tool, the whole BT runtime)
costs it ~0.15 s for names it never uses. A package lists where each name lives,
and the module is imported when the name is first read.
"""
from __future__ import annotations

from importlib import import_module
from typing import Any, Callable


def lazy_exports(package: str, where: dict[str, str]) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``__getattr__`` and ``__dir__`` for ``package``, whose public names live in ``where[name]`` (a module)."""
    namespace = import_module(package).__dict__

    def __getattr__(name: str) -> Any:
        module = where.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(import_module(f".{module}", package), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(where))

    return __getattr__, __dir__
