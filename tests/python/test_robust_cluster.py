"""The robust study on real Dask clusters gives the serial run's results to the bit.

A cluster here is a `dask scheduler` and two `dask worker` processes (one thread each) on
127.0.0.1 only, started by the test with bounded waits and lifetimes (the scheduler also stops
itself when idle, the workers when the scheduler is gone) and stopped at the end; and the
default LocalCluster. The serial reference runs with the Python co-simulation loop, the clusters
with the default engine (the native loop where it is built), so equality also covers the engines.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from flexjoint.robust.study import Options, run
from helpers import uncertainty_set

SET = uncertainty_set(m_link=1.0, k_relative=0.2, horizon=0.5, seed=5, samples=30, damping=0.01, d_link=0.5)
DATA_FILES = ("evaluations.csv", "evaluations.json", "summary.json")
START_TIMEOUT = 60.0
CERTIFY_CELLS = 40  # a small budget: the certificates' plumbing, serial and on the workers


def _options(tmp: Path, name: str, **changes) -> Options:
    set_file = tmp / "set.toml"
    if not set_file.exists():
        set_file.write_text(SET)
    return Options(
        set_file=str(set_file),
        out=str(tmp / name),
        figures=False,
        quiet=True,
        gain_sets=("paper", "sliding-study"),
        nominal_from="",
        certify_cells=CERTIFY_CELLS,
        **changes,
    )


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("robust")
    result = run(_options(tmp, "serial", serial=True, engine="python"))
    return tmp, result


def _dask_cli(venv_bin: Path) -> list[str]:
    exe = venv_bin / "dask"
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "dask"]


class Cluster:
    """`dask scheduler` + `dask worker` × n on 127.0.0.1, each in its own process group."""

    def __init__(self, tmp: Path, venv_bin: Path, workers: int = 2):
        self.tmp, self.procs, self.workers = tmp, [], []
        self.scheduler_file = tmp / "scheduler.json"
        env = {
            **os.environ,
            "OPENBLAS_NUM_THREADS": "1",
            "OMP_NUM_THREADS": "1",
            "DASK_DISTRIBUTED__SCHEDULER__IDLE_TIMEOUT": "120s",
        }
        cli = _dask_cli(venv_bin)
        self.log = open(tmp / "cluster.log", "w")
        self.procs.append(
            self._start(
                cli
                + [
                    "scheduler",
                    "--host",
                    "127.0.0.1",
                    "--port",
                    "0",
                    "--no-dashboard",
                    "--scheduler-file",
                    str(self.scheduler_file),
                ],
                env,
            )
        )
        deadline = time.monotonic() + START_TIMEOUT
        while not self.scheduler_file.exists():
            assert time.monotonic() < deadline, "the scheduler did not start"
            assert self.procs[0].poll() is None, "the scheduler exited"
            time.sleep(0.1)
        for i in range(workers):
            p = self._start(
                cli
                + [
                    "worker",
                    "--scheduler-file",
                    str(self.scheduler_file),
                    "--host",
                    "127.0.0.1",
                    "--nthreads",
                    "1",
                    "--nworkers",
                    "1",
                    "--no-dashboard",
                    "--name",
                    f"w{i}",
                    "--death-timeout",
                    "30",
                    "--lifetime",
                    "600s",
                    "--local-directory",
                    str(tmp / f"w{i}"),
                ],
                env,
            )
            self.procs.append(p)
            self.workers.append(p)
        from distributed import Client

        with Client(scheduler_file=str(self.scheduler_file), timeout=START_TIMEOUT) as c:
            c.wait_for_workers(workers, timeout=START_TIMEOUT)
            self.address = c.scheduler.address
        assert self.address.startswith("tcp://127.0.0.1:")

    def _start(self, cmd, env):
        return subprocess.Popen(
            cmd, env=env, stdout=self.log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, start_new_session=True
        )

    def kill_worker(self, i: int) -> int:
        """SIGKILL to worker i's nanny and worker process (its whole process group); returns how
        many tasks the scheduler had on that worker just before."""
        from distributed import Client

        with Client(self.address, timeout=10) as c:
            info = c.scheduler_info(n_workers=-1)["workers"]
            address = next(a for a, w in info.items() if w["name"] == f"w{i}")
            busy = len(c.processing(workers=[address])[address])
        os.killpg(self.workers[i].pid, signal.SIGKILL)
        self.workers[i].wait(timeout=30)
        return busy

    def n_workers(self) -> int:
        from distributed import Client

        with Client(self.address, timeout=10) as c:
            return len(c.scheduler_info(n_workers=-1)["workers"])

    def stop(self) -> None:
        for p in reversed(self.procs):
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGTERM)
                except ProcessLookupError:
                    pass
        for p in reversed(self.procs):
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(timeout=15)
        self.log.close()


@pytest.fixture
def cluster(tmp_path, venv_bin):
    c = Cluster(tmp_path, venv_bin)
    try:
        yield c
    finally:
        c.stop()
    assert all(p.poll() is not None for p in c.procs)


def _same_files(a: Path, b: Path) -> None:
    for name in DATA_FILES:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    # the certificates too, but for their wall times
    certificates = [json.loads((x / "certificate.json").read_text()) for x in (a, b)]
    for c in certificates:
        for record in c:
            assert record.pop("wall_s") > 0.0
    assert certificates[0] == certificates[1]


def test_serial_reference_is_a_real_study(serial):
    tmp, result = serial
    recs = result["records"]
    assert len(recs) == 3 * (1 + 8 + 30)  # (paper NDC, paper P-PI, sliding mode) × (nominal, corners, sample)
    assert {r["controller"] for r in recs} == {"NonlinearDamping", "CascadePPI", "SlidingMode"}
    rows = (tmp / "serial" / "evaluations.csv").read_text().splitlines()
    assert len(rows) == 1 + len(recs)
    s = {x["controller"]: x for x in result["summaries"]}
    assert 0.0 < s["CascadePPI"]["fraction_stable"] < 1.0  # the paper's P-PI loses stability with payload
    assert s["SlidingMode"]["fraction_stable"] == 1.0
    # the certifier ran on every gain set: the paper's two are unstable at sampled plants of the box
    certificates = {c["controller"]: c for c in result["certificates"]}
    assert set(certificates) == {"NonlinearDamping", "CascadePPI", "SlidingMode"}
    for ctl in ("NonlinearDamping", "CascadePPI"):
        assert certificates[ctl]["verdict"] == "counterexample" and certificates[ctl]["counterexample_rho"] >= 1.0
        assert s[ctl]["certificate"] == "counterexample"
    assert certificates["SlidingMode"]["cells_evaluated"] <= CERTIFY_CELLS


def test_cluster_through_scheduler_option_equals_serial(serial, cluster, capsys):
    from flexjoint.cli import main

    tmp, _ = serial
    out = tmp / "cli-cluster"
    code = main(
        [
            "robust",
            "evaluate",
            "--set",
            str(tmp / "set.toml"),
            "--gain-sets",
            "paper,sliding-study",
            "--scheduler",
            cluster.address,
            "--batch",
            "7",
            "--certify-cells",
            str(CERTIFY_CELLS),
            "--out",
            str(out),
            "--no-figures",
            "--quiet",
        ]
    )
    assert code == 0, capsys.readouterr().err
    _same_files(tmp / "serial", out)
    ran = json.loads((out / "run.json").read_text())
    assert ran["executor"]["address"] == cluster.address and ran["executor"]["workers"] == 2
    assert len(ran["timing"]["task_workers"]) == 2  # both workers did some of it


def test_killed_worker_mid_run_still_gives_identical_results(serial, cluster):
    tmp, _ = serial
    killed = []

    def on_batch(result):
        if not killed:  # after the first finished task, with the others in flight on both workers
            killed.append(cluster.kill_worker(0))

    result = run(_options(tmp, "fault", scheduler=cluster.address, batch_size=3, engine="python", on_batch=on_batch))
    assert killed and killed[0] >= 1, "the killed worker had no task to lose"
    assert cluster.n_workers() == 1
    _same_files(tmp / "serial", tmp / "fault")
    assert len(result["records"]) == 3 * 39


def test_local_cluster_with_other_batches_equals_serial(serial):
    tmp, _ = serial
    result = run(_options(tmp, "local", workers=2, batch_size=5))
    assert result["executor"]["local_cluster"] and result["executor"]["workers"] == 2
    assert result["executor"]["address"].startswith("tcp://127.0.0.1:")
    _same_files(tmp / "serial", tmp / "local")


def test_the_workers_get_the_native_library_with_the_fmus(monkeypatch, plant_fmu_path, controller_fmu_path):
    """A worker without the project's build loads the client's native loop library, shipped in
    the bundle like the FMUs; ``auto`` is ``$FLEXJOINT_ENGINE`` when the client sets it."""
    from flexjoint import native
    from flexjoint.robust import evaluation

    monkeypatch.delenv("FLEXJOINT_ENGINE", raising=False)
    bundle = evaluation.FmuBundle.from_files(plant_fmu_path, controller_fmu_path)
    assert bundle.engine == "auto" and bundle.native == native.find_library().read_bytes()
    # This process as such a worker: no library of its own, no bundle written yet.
    monkeypatch.setattr(native, "SEARCH_PATH", ())
    monkeypatch.setattr(native, "_CHOSEN", [])
    monkeypatch.setattr(evaluation, "_FILES", {})
    native.library.cache_clear()
    try:
        assert native.find_library() is None and evaluation.resolve_engine("auto") == "python"
        plant, _ = evaluation._fmu_files(bundle)
        assert native.find_library() == plant.parent / native.LIBRARY_NAME
        assert evaluation.resolve_engine("auto") == "native"
    finally:
        native.library.cache_clear()
    monkeypatch.setenv("FLEXJOINT_ENGINE", "python")
    chosen = evaluation.FmuBundle.from_files(plant_fmu_path, controller_fmu_path)
    assert (chosen.engine, chosen.native) == ("python", b"")
    explicit = evaluation.FmuBundle.from_files(plant_fmu_path, controller_fmu_path, "native")
    assert explicit.engine == "native" and explicit.native == bundle.native
