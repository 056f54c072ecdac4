"""Shared fixtures for the Python tests of the FMUs.

The FMUs are build products: `scripts/build-fmus.sh` writes them to <repo>/dist/. The test
command builds dist/ first, so a missing FMU is a failure (never a skip).

Set FLEXIBLE_JOINT_PLANT_FMU=/path/to/FlexibleJointPlant.fmu to test another file.
"""

from __future__ import annotations

import os
import pathlib

import pytest

REPO_ROOT = pathlib.Path(__file__).resolve().parents[2]
DIST_DIR = REPO_ROOT / "dist"
PLANT_FMU_NAME = "FlexibleJointPlant.fmu"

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
