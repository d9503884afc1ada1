"""Trajectories, sensor logs, events and the :class:`RunResult` of a run (DESIGN §5 JSON layout).

:mod:`.trajectory` holds a robot's bounded path (:class:`Trajectory`), :mod:`.sensor_log`
every reading (:class:`SensorLog`, stored column by column in :mod:`.columns`), and
:mod:`.results` the outcome (:class:`RobotResult`, :class:`RunResult`) and its JSON and CSV
files; the names are all given here.
"""

from .results import RobotResult, RunResult, _finite  # noqa: F401  (_finite: JSON-safe values, for tests)
from .sensor_log import SensorLog, SensorRecords
from .trajectory import Track, Trajectory, TrajectoryBatch

__all__ = ["Trajectory", "TrajectoryBatch", "Track", "SensorLog", "SensorRecords", "RobotResult", "RunResult"]
