"""Co-simulation, tuning and stability analysis of the flexible-joint FMUs through fmpy."""

from .fmu import FmuError, Slave
from .master import ClosedLoop, Trajectory
from .references import Sine, Step

__all__ = ["ClosedLoop", "FmuError", "Sine", "Slave", "Step", "Trajectory"]
