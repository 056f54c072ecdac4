"""Shared fixtures for the Python tests of the FMUs.

The FMUs are build products: `scripts/build-fmus.sh` writes them to <repo>/dist/. The test
command builds dist/ first, so a missing FMU is a failure (never a skip).

Set FLEXIBLE_JOINT_PLANT_FMU=/path/to/FlexibleJointPlant.fmu (FLEXIBLE_JOINT_CONTROLLER_FMU=
/path/to/FlexibleJointController.fmu) to test another file.
"""

from __future__ import annotations

import os
import pathlib
import re
import subprocess
import sys

import pytest

REPO_ROOT = pathlib.Path(__file__).resolve().parents[2]
DIST_DIR = REPO_ROOT / "dist"
PLANT_FMU_NAME = "FlexibleJointPlant.fmu"
CONTROLLER_FMU_NAME = "FlexibleJointController.fmu"

# Lines collected by the `report` fixture, printed in the terminal summary (visible with -q).
_REPORT_LINES: list[str] = []


@pytest.fixture(scope="session")
def repo_root() -> pathlib.Path:
    return REPO_ROOT


@pytest.fixture(scope="session")
def venv_bin() -> pathlib.Path:
    """bin/ of the Python environment running the tests (the project's .venv under the test command)."""
    import sys

    return pathlib.Path(sys.executable).parent


def _fmu_candidate(env_var: str, file_name: str) -> pathlib.Path:
    override = os.environ.get(env_var)
    return pathlib.Path(override).resolve() if override else DIST_DIR / file_name


def missing_fmu_message(path: pathlib.Path, env_var: str, file_name: str) -> str:
    override = os.environ.get(env_var)
    return f"{path} not found. Build the FMUs first (scripts/build-fmus.sh writes dist/{file_name})" + (
        f"; {env_var} is set to {override!r}" if override else ""
    )


@pytest.fixture(scope="session")
def plant_fmu_candidate() -> pathlib.Path:
    """Where the plant FMU should be (it may be missing)."""
    return _fmu_candidate("FLEXIBLE_JOINT_PLANT_FMU", PLANT_FMU_NAME)


@pytest.fixture(scope="session")
def plant_fmu_missing_message(plant_fmu_candidate) -> str:
    return missing_fmu_message(plant_fmu_candidate, "FLEXIBLE_JOINT_PLANT_FMU", PLANT_FMU_NAME)


@pytest.fixture(scope="session")
def plant_fmu_path(plant_fmu_candidate, plant_fmu_missing_message) -> pathlib.Path:
    """Path of the plant FMU; fails the test (not skip) when it is missing."""
    if not plant_fmu_candidate.is_file():
        pytest.fail(plant_fmu_missing_message, pytrace=False)
    return plant_fmu_candidate


@pytest.fixture(scope="session")
def plant_model_description(plant_fmu_path):
    import fmpy

    # validate=False: test_validate_fmu reports schema problems; the other tests still run.
    return fmpy.read_model_description(str(plant_fmu_path), validate=False)


@pytest.fixture(scope="session")
def plant_vr(plant_model_description) -> dict[str, int]:
    """Variable name -> value reference, read from modelDescription.xml."""
    return {v.name: v.valueReference for v in plant_model_description.modelVariables}


@pytest.fixture(scope="session")
def plant_unzip_dir(plant_fmu_path, tmp_path_factory) -> pathlib.Path:
    import fmpy

    target = tmp_path_factory.mktemp("plant_fmu")
    fmpy.extract(str(plant_fmu_path), unzipdir=str(target))
    return target


@pytest.fixture(scope="session")
def controller_fmu_path() -> pathlib.Path:
    """Path of the controller FMU; fails the test (not skip) when it is missing."""
    path = _fmu_candidate("FLEXIBLE_JOINT_CONTROLLER_FMU", CONTROLLER_FMU_NAME)
    if not path.is_file():
        pytest.fail(missing_fmu_message(path, "FLEXIBLE_JOINT_CONTROLLER_FMU", CONTROLLER_FMU_NAME), pytrace=False)
    return path


@pytest.fixture(scope="session")
def controller_model_description(controller_fmu_path):
    import fmpy

    return fmpy.read_model_description(str(controller_fmu_path), validate=False)


@pytest.fixture(scope="session")
def controller_vr(controller_model_description) -> dict[str, int]:
    """Variable name -> value reference of the controller, read from modelDescription.xml."""
    return {v.name: v.valueReference for v in controller_model_description.modelVariables}


@pytest.fixture(scope="session")
def fmutool_check():
    """fmutool_check(path): runs `fmutool -input path -check` and fails on any reported problem.

    Returns fmutool's output. Both of its checkers must have run and passed: the XSD schema
    ("compliant with FMI-2.0") and the FMI semantic rules ("No semantic error").
    """
    candidates = [pathlib.Path(sys.executable).parent / "fmutool", REPO_ROOT / ".venv" / "bin" / "fmutool"]
    exe = next((c for c in candidates if c.is_file()), None)
    if exe is None:
        pytest.fail(f"fmutool not found in {[str(c) for c in candidates]}; run scripts/setup-venv.sh", pytrace=False)

    def check(path: pathlib.Path) -> str:
        proc = subprocess.run(
            [str(exe), "-input", str(path), "-check"],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            timeout=300,
        )
        print(proc.stdout)
        bad = [line for line in proc.stdout.splitlines() if re.match(r"\s*(ERROR|CRITICAL|FATAL)\b", line)]
        assert proc.returncode == 0, f"fmutool -check exited {proc.returncode}:\n{proc.stdout}"
        assert not bad, "fmutool -check reported:\n" + "\n".join(bad)
        assert "compliant with FMI-2.0" in proc.stdout, proc.stdout
        assert "No semantic error" in proc.stdout, proc.stdout
        return proc.stdout

    return check


@pytest.fixture
def report(request):
    """report(text): print now (shown with -s) and repeat in the terminal summary."""

    def _report(text: str) -> None:
        line = f"{request.node.name}: {text}"
        print(line)
        _REPORT_LINES.append(line)

    return _report


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    if _REPORT_LINES:
        terminalreporter.section("measured numbers")
        for line in _REPORT_LINES:
            terminalreporter.write_line(line)


# --------------------------------------------------------------------------- two-link arm FMUs
# FLEXIBLE_JOINT_ARM2_FMU / FLEXIBLE_JOINT_ARM2_CONTROLLER_FMU override the dist/ paths.

ARM2_FMU_NAME = "FlexibleJointArm2.fmu"
ARM2_CONTROLLER_FMU_NAME = "FlexibleJointArm2Controller.fmu"


def _required_fmu(env_var: str, file_name: str) -> pathlib.Path:
    path = _fmu_candidate(env_var, file_name)
    if not path.is_file():
        pytest.fail(missing_fmu_message(path, env_var, file_name), pytrace=False)
    return path


@pytest.fixture(scope="session")
def arm2_fmu_path() -> pathlib.Path:
    """Path of FlexibleJointArm2.fmu; fails the test (not skip) when it is missing."""
    return _required_fmu("FLEXIBLE_JOINT_ARM2_FMU", ARM2_FMU_NAME)


@pytest.fixture(scope="session")
def arm2_controller_fmu_path() -> pathlib.Path:
    """Path of FlexibleJointArm2Controller.fmu; fails the test (not skip) when it is missing."""
    return _required_fmu("FLEXIBLE_JOINT_ARM2_CONTROLLER_FMU", ARM2_CONTROLLER_FMU_NAME)


@pytest.fixture(scope="session")
def arm2_model_description(arm2_fmu_path):
    import fmpy

    return fmpy.read_model_description(str(arm2_fmu_path), validate=False)


@pytest.fixture(scope="session")
def arm2_controller_model_description(arm2_controller_fmu_path):
    import fmpy

    return fmpy.read_model_description(str(arm2_controller_fmu_path), validate=False)
