"""Reads an SSP package and checks it before any simulation: every error names its culprit.

Checked: the zip itself; ``SystemStructure.ssd`` (SSP 1.0); each component's FMU in the package;
each connector against its FMU's variable (exists, same causality, same unit); each connection
(known elements and connectors, output to input, same units at both ends, one source per input);
each parameter set (``resources/*.ssv``): every name a parameter of a component, every value
finite, inside the variable's range and in its unit.
"""

from __future__ import annotations

import math
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from xml.etree import ElementTree as ET

from .fmu_info import FmuInfo, SspError, parse_model_description

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
    "fj": "https://github.com/flexjoint/ssp/experiment",
}


@dataclass(frozen=True)
class Component:
    name: str
    source: str  # path inside the package
    fmu: FmuInfo


@dataclass(frozen=True)
class Connection:
    start: tuple[str, str]  # (element, connector)
    end: tuple[str, str]


@dataclass
class Package:
    path: Path
    name: str
    components: dict[str, Component]
    connections: list[Connection]
    parameter_sets: dict[str, dict[str, float]]  # name → {"component.variable": value}
    descriptions: dict[str, str]
    experiments: dict[str, tuple[float | None, float | None]]  # set → (stop time, step) it was made for
    default_set: str | None
    start_time: float
    stop_time: float | None
    step_size: float | None
    entries: list[str] = field(default_factory=list)

    def parameter_set(self, name: str | None) -> dict[str, float]:
        name = name or self.default_set
        if name is None:
            return {}
        try:
            return self.parameter_sets[name]
        except KeyError:
            known = ", ".join(sorted(self.parameter_sets))
            raise SspError(f"{self.path}: no parameter set {name!r} (resources/ has: {known})") from None


def _parse(data: bytes, where: str) -> ET.Element:
    try:
        return ET.fromstring(data)
    except ET.ParseError as e:
        raise SspError(f"{where}: not well-formed XML: {e}") from None


def _float(x: str | None, where: str) -> float | None:
    if x is None:
        return None
    try:
        return float(x)
    except ValueError:
        raise SspError(f"{where}: {x!r} is not a number") from None


def experiment_of(data: bytes, where: str) -> tuple[float | None, float | None]:
    """(stop time, step size) of this project's experiment annotation of an SSV, if any."""
    e = _parse(data, where).find("ssv:Annotations/ssc:Annotation/fj:Experiment", NS)
    if e is None:
        return None, None
    return _float(e.get("stopTime"), where), _float(e.get("stepSize"), where)


def parse_ssv(data: bytes, where: str) -> tuple[str, str, dict[str, tuple[float, str | None]]]:
    """(name, description, {parameter: (value, unit)}) of an SSV file (Real parameters only)."""
    root = _parse(data, where)
    if root.tag != f"{{{NS['ssv']}}}ParameterSet" or root.get("version") != "1.0":
        raise SspError(f"{where}: not an SSP 1.0 ssv:ParameterSet")
    values = {}
    for p in root.iterfind("ssv:Parameters/ssv:Parameter", NS):
        name = p.get("name")
        real = p.find("ssv:Real", NS)
        if real is None:
            kind = next(iter(p)).tag.split("}")[-1] if len(p) else "nothing"
            raise SspError(f"{where}: parameter {name!r} is {kind}, but these FMUs take Real parameters only")
        values[name] = (_float(real.get("value"), f"{where}: parameter {name!r}"), real.get("unit"))
    return root.get("name"), root.get("description", ""), values


def check_value(fmu: FmuInfo, component: str, variable: str, value: float, unit: str | None, where: str) -> None:
    v = fmu.variables.get(variable)
    if v is None:
        raise SspError(f"{where}: {component}.{variable}: {fmu.identifier} has no variable {variable!r}")
    if v.causality != "parameter" or v.variability not in ("fixed", "tunable"):
        raise SspError(f"{where}: {component}.{variable} is a {v.causality} of {fmu.identifier}, not a parameter")
    if v.type != "Real":
        raise SspError(f"{where}: {component}.{variable} is an {v.type} of {fmu.identifier}, not a Real")
    if not math.isfinite(value):
        raise SspError(f"{where}: {component}.{variable} = {value} is not finite")
    if (v.min is not None and value < v.min) or (v.max is not None and value > v.max):
        raise SspError(f"{where}: {component}.{variable} = {value!r} is outside its range [{v.min}, {v.max}]")
    if unit is not None and unit != v.unit:
        raise SspError(f"{where}: {component}.{variable} is given in {unit!r}, the FMU's unit is {v.unit!r}")


def read_package(path: str | Path) -> Package:
    path = Path(path)
    try:
        z = zipfile.ZipFile(path)
    except FileNotFoundError:
        raise SspError(f"{path}: no such SSP package") from None
    except zipfile.BadZipFile as e:
        raise SspError(f"{path}: not a zip archive, so not an SSP package ({e})") from None
    with z:
        try:
            bad = z.testzip()
        except zlib.error as e:  # a damaged deflate stream, not just a wrong CRC
            raise SspError(f"{path}: corrupt zip ({e})") from None
        if bad is not None:
            raise SspError(f"{path}: corrupt zip entry {bad}")
        entries = z.namelist()
        if "SystemStructure.ssd" not in entries:
            raise SspError(f"{path}: no SystemStructure.ssd at the package root")
        where = f"{path}!SystemStructure.ssd"
        root = _parse(z.read("SystemStructure.ssd"), where)
        if root.tag != f"{{{NS['ssd']}}}SystemStructureDescription" or root.get("version") != "1.0":
            raise SspError(f"{where}: not an SSP 1.0 ssd:SystemStructureDescription")
        system = root.find("ssd:System", NS)
        if system is None:
            raise SspError(f"{where}: no ssd:System")
        components: dict[str, Component] = {}
        for c in system.iterfind("ssd:Elements/ssd:Component", NS):
            name, source = c.get("name"), c.get("source")
            if source not in entries:
                raise SspError(f"{where}: component {name!r} needs {source}, which the package does not contain")
            fmu_where = f"{path}!{source}"
            try:
                with zipfile.ZipFile(z.open(source)) as fz:
                    md = fz.read("modelDescription.xml")
            except (zipfile.BadZipFile, KeyError) as e:
                raise SspError(f"{fmu_where}: not an FMU archive ({e})") from None
            fmu = parse_model_description(md, fmu_where)
            for conn in c.iterfind("ssd:Connectors/ssd:Connector", NS):
                cname, kind = conn.get("name"), conn.get("kind")
                v = fmu.variables.get(cname)
                if v is None:
                    raise SspError(f"{where}: connector {name}.{cname}: {fmu.identifier} has no variable {cname!r}")
                if v.causality != kind:
                    raise SspError(
                        f"{where}: connector {name}.{cname} is an {kind}, the FMU's variable an {v.causality}"
                    )
                real = conn.find("ssc:Real", NS)
                unit = real.get("unit") if real is not None else None
                if real is not None and unit != v.unit:
                    raise SspError(
                        f"{where}: connector {name}.{cname} has unit {unit!r}, {fmu.identifier}'s variable {v.unit!r}"
                    )
            components[name] = Component(name, source, fmu)
        connections = []
        fed: dict[tuple[str, str], tuple[str, str]] = {}
        for c in system.iterfind("ssd:Connections/ssd:Connection", NS):
            start = (c.get("startElement"), c.get("startConnector"))
            end = (c.get("endElement"), c.get("endConnector"))
            ends = []
            for (element, connector), role in ((start, "output"), (end, "input")):
                label = f"connection {start[0]}.{start[1]} -> {end[0]}.{end[1]}"
                if element not in components:
                    raise SspError(f"{where}: {label}: no component {element!r}")
                fmu = components[element].fmu
                v = fmu.variables.get(connector)
                if v is None:
                    raise SspError(f"{where}: {label}: {fmu.identifier} ({element}) has no variable {connector!r}")
                if v.causality != role:
                    raise SspError(f"{where}: {label}: {element}.{connector} is an {v.causality}, not an {role}")
                ends.append(v)
            if ends[0].unit != ends[1].unit:
                raise SspError(
                    f"{where}: connection {start[0]}.{start[1]} -> {end[0]}.{end[1]} joins units "
                    f"{ends[0].unit!r} and {ends[1].unit!r}"
                )
            if end in fed:
                raise SspError(f"{where}: input {end[0]}.{end[1]} is connected twice")
            fed[end] = start
            connections.append(Connection(start, end))
        default = None
        for b in system.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", NS):
            source = b.get("source")
            if source not in entries:
                raise SspError(f"{where}: parameter binding to {source}, which the package does not contain")
            default = Path(source).stem
        sets, descriptions, experiments = {}, {}, {}
        for entry in sorted(
            e for e in entries if e.startswith("resources/") and e.endswith(".ssv") and e.count("/") == 1
        ):
            swhere = f"{path}!{entry}"
            name, description, values = parse_ssv(z.read(entry), swhere)
            if name != Path(entry).stem:
                raise SspError(f"{swhere}: the parameter set is named {name!r}, its file {Path(entry).stem!r}")
            checked = {}
            for full, (value, unit) in values.items():
                component, _, variable = full.partition(".")
                if component not in components:
                    raise SspError(f"{swhere}: parameter {full!r}: no component {component!r} in the system")
                check_value(components[component].fmu, component, variable, value, unit, swhere)
                checked[full] = value
            sets[name], descriptions[name] = checked, description
            experiments[name] = experiment_of(z.read(entry), swhere)
        # Component bindings (bare names; libcosim and Ecos read only these): each must be the
        # component's part of a whole set.
        for c in system.iterfind("ssd:Elements/ssd:Component", NS):
            for b in c.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", NS):
                source, cname = b.get("source"), c.get("name")
                if source not in entries:
                    raise SspError(f"{where}: component {cname!r} binds {source}, which the package does not contain")
                _, _, values = parse_ssv(z.read(source), f"{path}!{source}")
                whole = sets.get(Path(source).parent.name, {})
                mine = {k.split(".", 1)[1]: v for k, v in whole.items() if k.split(".", 1)[0] == cname}
                if {k: v for k, (v, _) in values.items()} != mine:
                    raise SspError(
                        f"{path}!{source}: differs from {cname}'s values in resources/{Path(source).parent.name}.ssv"
                    )
        experiment = root.find("ssd:DefaultExperiment", NS)
        start = _float(experiment.get("startTime"), where) if experiment is not None else None
        stop = _float(experiment.get("stopTime"), where) if experiment is not None else None
        fixed = root.find(
            "ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation/osp:Algorithm/osp:FixedStepAlgorithm", NS
        )
        step = _float(fixed.get("baseStepSize"), where) if fixed is not None else None
    return Package(path, root.get("name"), components, connections, sets, descriptions, experiments, default,
                   start or 0.0, stop, step, entries)  # fmt: skip
