"""Writes the SSP 1.0 packages: ``SystemStructure.ssd`` at the root, the FMUs and the ``.ssv``
parameter sets in ``resources/`` (docs/ssp.md). Standard library only, so that the build runs it
with any Python 3; the same bytes for the same inputs (sorted entries, fixed timestamps).

Connectors are typed from each FMU's model description (``ssc:Real`` with its unit, the units
declared once in ``ssd:Units``). Two tool annotations, each in its own namespace and ignored by the
others: libcosim's ``com.opensimulationplatform`` (fixed-step algorithm and step size) and
OMSimulator's ``org.openmodelica`` (its fixed-step master and step size).
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

from .fmu_info import FmuInfo, read_fmu
from .systems import ParameterSet, System, all_systems

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
    "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd",
    # This project's annotation of a parameter set: the experiment its numbers belong to.
    "fj": "https://github.com/flexjoint/ssp/experiment",
}
EXPERIMENT_ANNOTATION = "org.flexjoint.experiment"
FMU_TYPE = "application/x-fmu-sharedlibrary"
ZIP_DATE = (1980, 1, 1, 0, 0, 0)


def _q(tag: str) -> str:
    prefix, local = tag.split(":")
    return f"{{{NS[prefix]}}}{local}"


def _el(parent: ET.Element | None, tag: str, **attrs) -> ET.Element:
    attrs = {k.rstrip("_"): (v if isinstance(v, str) else repr(float(v))) for k, v in attrs.items() if v is not None}
    return ET.Element(_q(tag), attrs) if parent is None else ET.SubElement(parent, _q(tag), attrs)


def _num(x: float) -> str:
    return repr(float(x))


def _xml(root: ET.Element, namespaces: list[str]) -> bytes:
    # ElementTree declares only the namespaces used; the annotations' ones are declared on the root
    # (libcosim looks its prefix up on an ancestor) by registering every prefix we use.
    for p, uri in NS.items():
        ET.register_namespace(p, uri)
    ET.indent(root)
    text = ET.tostring(root, encoding="unicode")
    # Declare the tool namespaces on the root even where ElementTree would put them lower.
    head, rest = text.split(">", 1)
    for p in namespaces:
        decl = f'xmlns:{p}="{NS[p]}"'
        if decl not in head:
            head += f" {decl}"
    return ('<?xml version="1.0" encoding="UTF-8"?>\n' + head + ">" + rest + "\n").encode()


def _units(parent: ET.Element, tag: str, units: dict[str, dict[str, int]]) -> None:
    if not units:
        return
    us = _el(parent, tag)
    for name in sorted(units):
        u = _el(us, "ssc:Unit", name=name)
        _el(u, "ssc:BaseUnit", **{k: str(v) for k, v in units[name].items() if v})


def ssv(system: System, pset: ParameterSet, fmus: dict[str, FmuInfo], only: str | None = None) -> bytes:
    """The parameter set as an SSV file; names are hierarchical (``component.variable``), or with
    ``only``, the bare names of that component's values (for a binding on the component)."""
    description = pset.description if only is None else f"{pset.description} The values of {only} alone."
    root = _el(None, "ssv:ParameterSet", version="1.0", name=pset.name, description=description)
    params = _el(root, "ssv:Parameters")
    units: dict[str, dict[str, int]] = {}
    for name, value in pset.values.items():
        component, variable = name.split(".", 1)
        if only is not None and component != only:
            continue
        v = fmus[system.components[component]].variable(variable)
        p = _el(params, "ssv:Parameter", name=name if only is None else variable)
        _el(p, "ssv:Real", value=_num(value), unit=v.unit)
        if v.unit:
            units[v.unit] = fmus[system.components[component]].units[v.unit]
    _units(root, "ssv:Units", units)
    # The stop time and step of the study the numbers come from (a set for a 4 s sine run over
    # the 2 s of the DefaultExperiment would give another SSE); tools may ignore it.
    note = _el(_el(root, "ssv:Annotations"), "ssc:Annotation", type=EXPERIMENT_ANNOTATION)
    _el(note, "fj:Experiment", stopTime=_num(pset.stop_time), stepSize=_num(pset.step_size))
    return _xml(root, [])


def sources(system: System) -> dict[str, str]:
    """Each component's FMU in the package. An FMU that serves several components is stored once
    per component (resources/<component>/<FMU>.fmu): Ecos 0.7.2 sends the values of every instance
    of one FMU file to the last instance (measured with the arm's two references)."""
    ids = list(system.components.values())
    return {
        name: f"resources/{name}/{identifier}.fmu" if ids.count(identifier) > 1 else f"resources/{identifier}.fmu"
        for name, identifier in system.components.items()
    }


def ssd(system: System, fmus: dict[str, FmuInfo]) -> bytes:
    root = _el(None, "ssd:SystemStructureDescription", version="1.0", name=system.name)
    sys_el = _el(root, "ssd:System", name=system.name, description=system.description)
    bindings = _el(sys_el, "ssd:ParameterBindings")
    _el(bindings, "ssd:ParameterBinding", source=f"resources/{system.default_set.name}.ssv")
    elements = _el(sys_el, "ssd:Elements")
    units: dict[str, dict[str, int]] = {}
    inputs = {end for _, end in system.connections}
    where = sources(system)
    for name, identifier in system.components.items():
        info = fmus[identifier]
        comp = _el(elements, "ssd:Component", name=name, source=where[name], type=FMU_TYPE)
        conns = _el(comp, "ssd:Connectors")
        # The default set once more on each component it parametrizes, with bare names: libcosim and
        # Ecos apply only component bindings (measured: both ignore the system binding). Same values,
        # so the SSP rule that the system binding takes precedence changes nothing.
        if any(k.split(".", 1)[0] == name for k in system.default_set.values):
            _el(_el(comp, "ssd:ParameterBindings"), "ssd:ParameterBinding",
                        source=f"resources/{system.default_set.name}/{name}.ssv")  # fmt: skip
        # Every output, and the connected inputs, in model-description order. An unconnected input
        # keeps its start value; it is left out because fmpy 0.3.32's simulate_ssp feeds a listed
        # but unconnected input another connector's value (the plant's tau_l got tau_m).
        for v in info.variables.values():
            if v.causality == "input" and f"{name}.{v.name}" not in inputs:
                continue
            if v.causality not in ("input", "output"):
                continue
            c = _el(conns, "ssd:Connector", name=v.name, kind=v.causality)
            _el(c, "ssc:Real", unit=v.unit)
            if v.unit:
                units[v.unit] = info.units[v.unit]
    connections = _el(sys_el, "ssd:Connections")
    for start, end in system.connections:
        (se, sc), (ee, ec) = start.split(".", 1), end.split(".", 1)
        _el(connections, "ssd:Connection", startElement=se, startConnector=sc, endElement=ee, endConnector=ec)
    annotations = _el(sys_el, "ssd:Annotations")
    oms = _el(annotations, "ssc:Annotation", type="org.openmodelica")
    oms_info = _el(_el(oms, "oms:Annotations"), "oms:SimulationInformation")
    _el(oms_info, "oms:FixedStepMaster", description="oms-ma", stepSize=_num(system.step_size))
    _units(root, "ssd:Units", units)
    experiment = _el(root, "ssd:DefaultExperiment", startTime=_num(0.0), stopTime=_num(system.stop_time))
    osp = _el(_el(experiment, "ssd:Annotations"), "ssc:Annotation", type="com.opensimulationplatform")
    _el(_el(osp, "osp:Algorithm"), "osp:FixedStepAlgorithm", baseStepSize=_num(system.step_size))
    return _xml(root, ["osp", "oms"])


def package(system: System, fmu_dir: Path, out: Path) -> Path:
    """Writes ``out/<system.name>.ssp`` from the FMUs in ``fmu_dir``."""
    fmus = {identifier: read_fmu(fmu_dir / f"{identifier}.fmu") for identifier in set(system.components.values())}
    entries = {"SystemStructure.ssd": ssd(system, fmus)}
    for name, source in sources(system).items():
        entries[source] = (fmu_dir / f"{system.components[name]}.fmu").read_bytes()
    for pset in system.parameter_sets:
        entries[f"resources/{pset.name}.ssv"] = ssv(system, pset, fmus)
        for component in sorted({k.split(".", 1)[0] for k in pset.values}):
            entries[f"resources/{pset.name}/{component}.ssv"] = ssv(system, pset, fmus, only=component)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{system.name}.ssp"
    tmp = path.with_suffix(".ssp.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for name in sorted(entries):
            info = zipfile.ZipInfo(name, ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            z.writestr(info, entries[name])
    tmp.replace(path)
    return path


def build_all(fmu_dir: Path, out: Path, summary: Path | None = None, certificates: Path | None = None) -> list[Path]:
    """Every package; the tuned-* sets from the reproduction's summary.json and the robust study's
    certificate.json where they are there."""
    rows = json.loads(summary.read_text()) if summary is not None and summary.is_file() else []
    certs = json.loads(certificates.read_text()) if certificates is not None and certificates.is_file() else []
    return [package(s, fmu_dir, out) for s in all_systems(rows, certs)]
