"""Drive the plant FMU through fmpy's low-level FMI 2.0 Co-Simulation API (FMU2Slave).

All value references come from the model description, looked up by variable name.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np
from fmpy.fmi2 import FMU2Slave

OUTPUT_NAMES = ("theta_l", "omega_l", "theta_m", "omega_m", "tau_s")
STATE_OUTPUTS = ("theta_l", "omega_l", "theta_m", "omega_m")


@dataclasses.dataclass
class PlantRun:
    times: np.ndarray  # (n + 1,), t_k = k * h
    outputs: dict[str, np.ndarray]  # name -> (n + 1,) values at t_k

    def states(self) -> np.ndarray:
        """(n + 1, 4) array with columns theta_l, omega_l, theta_m, omega_m."""
        return np.column_stack([self.outputs[name] for name in STATE_OUTPUTS])


def value_references(model_description) -> dict[str, int]:
    return {v.name: v.valueReference for v in model_description.modelVariables}


def run_plant(
    model_description,
    unzip_dir,
    step_size: float,
    n_steps: int,
    values: Mapping[str, float] = {},
    tolerance: float | None = None,
    instance_name: str = "plant",
    integers: Mapping[str, int] = {},
) -> PlantRun:
    """Simulate n_steps communication steps of size step_size from t = 0.

    `values` (parameters and inputs, by name) are set with fmi2SetReal in initialization mode,
    `integers` (enumerations: the plant's `stepping`) with fmi2SetInteger;
    inputs stay constant. `tolerance=None` calls fmi2SetupExperiment with toleranceDefined =
    false, so the FMU uses its default. Communication points are t_k = k * step_size (computed,
    not accumulated); outputs are read at t_0 (after initialization) and after every step.
    """
    vr = value_references(model_description)
    missing = [name for name in list(values) + list(integers) + list(OUTPUT_NAMES) if name not in vr]
    if missing:
        raise KeyError(f"variables not in modelDescription.xml: {missing}")
    out_vrs = [vr[name] for name in OUTPUT_NAMES]

    fmu = FMU2Slave(
        guid=model_description.guid,
        unzipDirectory=str(unzip_dir),
        modelIdentifier=model_description.coSimulation.modelIdentifier,
        instanceName=instance_name,
    )
    data = np.empty((n_steps + 1, len(OUTPUT_NAMES)))
    times = np.arange(n_steps + 1) * step_size
    instantiated = False
    try:
        fmu.instantiate()
        instantiated = True
        fmu.setupExperiment(tolerance=tolerance, startTime=0.0)
        fmu.enterInitializationMode()
        if values:
            names = list(values)
            fmu.setReal([vr[name] for name in names], [float(values[name]) for name in names])
        if integers:
            fmu.setInteger([vr[name] for name in integers], [int(v) for v in integers.values()])
        fmu.exitInitializationMode()
        data[0] = fmu.getReal(out_vrs)
        for k in range(n_steps):
            fmu.doStep(currentCommunicationPoint=k * step_size, communicationStepSize=step_size)
            data[k + 1] = fmu.getReal(out_vrs)
        fmu.terminate()
    finally:
        if instantiated:
            fmu.freeInstance()
        fmu.freeLibrary()
    return PlantRun(times=times, outputs={name: data[:, i] for i, name in enumerate(OUTPUT_NAMES)})
