"""The MCAP event store: the only place events are encoded and decoded.

The names below load their module on first use (PEP 562), so ``from llm_mars.log.reader
import LogReader`` -- what ``llm-mars ask`` needs -- does not import the writer, the
recovery tool and the rest (~0.1 s of a fresh process).
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

_WHERE = {
    "CorruptLogError": "errors", "EmptyLogError": "errors", "LogError": "errors", "LogNotFoundError": "errors",
    "NotALogError": "errors",
    "CheckResult": "inspect", "LogInfo": "inspect", "check_log": "inspect", "log_info": "inspect",
    "LogReader": "reader", "read_records": "reader",
    "RecoverReport": "recover", "recover_log": "recover",
    "LogWriter": "writer",
}
__all__ = sorted(_WHERE)

if TYPE_CHECKING:
    from .errors import CorruptLogError, EmptyLogError, LogError, LogNotFoundError, NotALogError
    from .inspect import CheckResult, LogInfo, check_log, log_info
    from .reader import LogReader, read_records
    from .recover import RecoverReport, recover_log
    from .writer import LogWriter


__getattr__, __dir__ = lazy_exports(__name__, _WHERE)
