"""Where the package finds the repository's build outputs and writes its results.

The package runs from its source tree (an editable install, scripts/setup-venv.sh), so the
repository root is two folders above this file. scripts/build-fmus.sh writes the FMUs to dist/
as <model identifier>.fmu; the FMU crates may move, the archive names do not.
"""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
RESULTS = ROOT / "results"


def fmu_file(identifier: str) -> Path:
    """dist/<identifier>.fmu, the archive scripts/build-fmus.sh writes for that model identifier."""
    return DIST / f"{identifier}.fmu"


PLANT_FMU = fmu_file("FlexibleJointPlant")
CONTROLLER_FMU = fmu_file("FlexibleJointController")
ARM2_FMU = fmu_file("FlexibleJointArm2")
ARM2_CONTROLLER_FMU = fmu_file("FlexibleJointArm2Controller")
