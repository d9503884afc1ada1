"""Drive systems, one registry keyed by the YAML ``drive.type``.

Each module registers its class with ``@DRIVES.register(name, schema)``.
"""

from __future__ import annotations

from ..config.registry import DRIVES
from .base import Drive
from .differential import DifferentialDrive
from .mecanum import MecanumDrive, MecanumWheels
from .ackermann import AckermannCommand, AckermannDrive
from .ddd import DDDCommand, DDDDrive
from .fws import FWSCommand, FWSDrive

__all__ = ["DRIVES", "Drive", "DifferentialDrive", "MecanumDrive", "MecanumWheels", "AckermannDrive",
           "AckermannCommand", "DDDDrive", "DDDCommand", "FWSDrive", "FWSCommand"]
