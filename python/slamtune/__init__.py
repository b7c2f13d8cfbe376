"""slamtune from Python: trajectories and metrics, studies as DataFrames, ask/tell.

Everything here calls slamtune's C++ libraries (compiled modules ``slamtune._traj`` and, loaded
on first use of a study, ``slamtune._study``); nothing is implemented twice. See
docs/usage/python.md.
"""

from ._traj import (
    ApeResult,
    DriftResult,
    InputError,
    RpeResult,
    Trajectory,
    ape,
    drift,
    read_trajectory,
    rpe,
)
from .study import Study

__all__ = [
    "ApeResult",
    "DriftResult",
    "InputError",
    "RpeResult",
    "Study",
    "Trajectory",
    "ape",
    "drift",
    "read_trajectory",
    "rpe",
]
