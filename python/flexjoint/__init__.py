"""Co-simulation, tuning and stability analysis of the flexible-joint FMUs through fmpy."""

import os as _os

# The linear algebra here is on 5×5 matrices, and parallelism comes from processes: a BLAS
# thread pool per process only competes for the cores (it doubled the cost of a stability-aware
# tuning on 2 cores). Effective only if numpy is not imported yet; an explicit setting wins.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    _os.environ.setdefault(_var, "1")

from .cosim import GaussSeidel, Wiring  # noqa: E402
from .fmu import FmuError, Slave  # noqa: E402
from .master import ClosedLoop, Trajectory  # noqa: E402
from .references import Sine, Step  # noqa: E402

__all__ = ["ClosedLoop", "FmuError", "GaussSeidel", "Sine", "Slave", "Step", "Trajectory", "Wiring"]
