"""Run logs: typed records → MCAP (protobuf, LZ4 or zstd chunks, provenance), read back, and viewed in Rerun.

Write with :class:`Recorder`, read with :class:`LogReader` (or :func:`read_log`), replay with
``python -m rskills.logs.replay RUN [--save out.rrd]``.
"""

from .errors import LogError
from .messages import (
                       Arrays,
                       BallTruth,
                       Estimate,
                       LearnerQuery,
                       LearnerSample,
                       Measurement,
                       Metrics,
                       Record,
                       Trajectory,
                       Trial,
)
from .reader import LogReader, read_log
from .recorder import Recorder

__all__ = ["Arrays", "BallTruth", "Estimate", "LearnerQuery", "LearnerSample", "LogError", "LogReader",
           "Measurement", "Metrics", "Record", "Recorder", "Trajectory", "Trial", "read_log"]
