"""The MCAP event store: the only place events are encoded and decoded."""
from .errors import CorruptLogError, EmptyLogError, LogError, LogNotFoundError, NotALogError
from .inspect import CheckResult, LogInfo, check_log, log_info
from .reader import LogReader, read_records
from .record import EventSink, ListSink, Record, make_record
from .recover import RecoverReport, recover_log
from .writer import LogWriter

__all__ = [
    "CheckResult", "CorruptLogError", "EmptyLogError", "EventSink", "ListSink", "LogError", "LogInfo",
    "LogNotFoundError", "LogReader", "LogWriter", "NotALogError", "Record", "RecoverReport", "check_log",
    "log_info", "make_record", "read_records", "recover_log",
]
