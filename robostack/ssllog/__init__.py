"""The official SSL log file format (ssl-go-tools / ssl-logtools): reader, writer, summary.

A package of its own because it serves both inputs: its records carry raw SSL-Vision, tracker and Referee
datagrams exactly as they were received (MCAP recording and conversion do not exist yet). Nothing here decodes
a payload except ``summary`` (team names for ``robostack log info``).
"""

from robostack.ssllog.format import LogFormatError, LogRecord, MessageType
from robostack.ssllog.reader import LogReader
from robostack.ssllog.writer import LogWriter

__all__ = ["LogFormatError", "LogReader", "LogRecord", "LogWriter", "MessageType"]
