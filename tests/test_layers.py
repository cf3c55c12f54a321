"""The package's layers hold: the import-linter contracts of pyproject.toml ([tool.importlinter]) are kept.

An import that runs up a layer, a circle between top-level packages, or a top-level package that no
layer names breaks a contract, and this test prints which import did it (``lint-imports`` says the
same)."""
from __future__ import annotations

from pathlib import Path

import pytest
from importlinter.cli import lint_imports

ROOT = Path(__file__).resolve().parent.parent


def test_import_contracts_are_kept(capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    code = lint_imports(config_filename=str(ROOT / "pyproject.toml"), no_cache=True, no_logo=True)
    out = capsys.readouterr().out
    assert code == 0, out
