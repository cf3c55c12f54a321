"""``python -m llm_mars.training`` reads its arguments: help and a wrong word train nothing."""
import pytest

from llm_mars import training


def test_help_and_no_action_train_nothing(capsys, monkeypatch):
    ran = []
    monkeypatch.setattr(training, "main_default", lambda *a: ran.append(a))
    with pytest.raises(SystemExit) as e:
        training._main(["--help"])
    assert e.value.code == 0 and "run" in capsys.readouterr().out
    training._main([])
    assert ran == [] and "usage" in capsys.readouterr().out
    with pytest.raises(SystemExit) as e:
        training._main(["--bt-minutes", "3"])
    assert e.value.code == 2 and ran == []


def test_run_passes_its_budget(monkeypatch):
    ran = []
    monkeypatch.setattr(training, "main_default", lambda *a: ran.append(a))
    training._main(["run", "out/x", "--base-minutes", "1", "--bt-minutes", "2"])
    assert ran == [("out/x", 1.0, 2.0, 4.0)]
