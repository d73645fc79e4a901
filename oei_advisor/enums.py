"""The enums every layer shares (physics, core, ROS edge, report), in a home of their own: the
advisory's validity, the speed objective and the cruise schedule. Their values are the
messages' constants (test_enums_match_messages.py)."""

from __future__ import annotations

import enum


class Validity(enum.IntEnum):
    VALID = 0
    DEGRADED = 1
    INVALID = 2


class Objective(enum.Enum):
    RANGE = 0
    ENDURANCE = 1


class Schedule(enum.Enum):
    CONSTANT_ALTITUDE_CONSTANT_SPEED = 0     # Eq. 17/18 (the thesis's main schedule)
    CONSTANT_LIFT_CONSTANT_SPEED = 1         # cruise climb, Eq. 28/29
    CONSTANT_ALTITUDE_CONSTANT_LIFT = 2      # Eq. 30/31
