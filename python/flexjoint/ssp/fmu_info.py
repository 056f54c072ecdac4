"""What the SSP tools need of an FMU's model description: its variables (name, causality, type,
unit, range, variability) and unit definitions. Standard library only (the build uses it)."""

from __future__ import annotations

import zipfile
from dataclasses import dataclass
from pathlib import Path
from xml.etree import ElementTree as ET


class SspError(Exception):
    """A package, SSD, SSV or FMU that cannot be used; the message names the culprit."""


@dataclass(frozen=True)
class Variable:
    name: str
    value_reference: int
    causality: str
    variability: str
    type: str  # Real, Integer, Boolean, String, Enumeration
    unit: str | None
    min: float | None
    max: float | None
    start: str | None


@dataclass(frozen=True)
class FmuInfo:
    identifier: str
    guid: str
    variables: dict[str, Variable]
    units: dict[str, dict[str, int]]
    source: str
    # Whether an output depends directly on an input (ModelStructure; no list means all).
    feedthrough: bool

    def variable(self, name: str) -> Variable:
        try:
            return self.variables[name]
        except KeyError:
            raise SspError(f"{self.source}: {self.identifier} has no variable {name!r}") from None


def _float(x: str | None) -> float | None:
    return None if x is None else float(x)


def parse_model_description(xml: bytes, source: str) -> FmuInfo:
    try:
        root = ET.fromstring(xml)
    except ET.ParseError as e:
        raise SspError(f"{source}: modelDescription.xml is not XML: {e}") from None
    cs = root.find("CoSimulation")
    if cs is None:
        raise SspError(f"{source}: not a Co-Simulation FMU")
    units = {}
    for u in root.iterfind("UnitDefinitions/Unit"):
        base = u.find("BaseUnit")
        units[u.get("name")] = {k: int(v) for k, v in (base.attrib if base is not None else {}).items()}
    types = {}
    for t in root.iterfind("TypeDefinitions/SimpleType"):
        kind = next(iter(t))
        types[t.get("name")] = kind.attrib
    variables = {}
    for sv in root.iterfind("ModelVariables/ScalarVariable"):
        kind = next(iter(sv))
        attrs = {**types.get(kind.get("declaredType"), {}), **kind.attrib}
        variables[sv.get("name")] = Variable(
            name=sv.get("name"),
            value_reference=int(sv.get("valueReference")),
            causality=sv.get("causality", "local"),
            variability=sv.get("variability", "continuous"),
            type=kind.tag,
            unit=attrs.get("unit"),
            min=_float(attrs.get("min")),
            max=_float(attrs.get("max")),
            start=kind.get("start"),
        )
    ordered = list(variables.values())
    inputs = {i + 1 for i, v in enumerate(ordered) if v.causality == "input"}
    feedthrough = False
    for u in root.iterfind("ModelStructure/Outputs/Unknown"):
        deps = u.get("dependencies")
        listed = set(map(int, deps.split())) if deps is not None else inputs
        feedthrough |= bool(listed & inputs)
    return FmuInfo(cs.get("modelIdentifier"), root.get("guid"), variables, units, source, feedthrough)


def read_fmu(path: Path, source: str | None = None) -> FmuInfo:
    source = source or str(path)
    try:
        with zipfile.ZipFile(path) as z:
            xml = z.read("modelDescription.xml")
    except FileNotFoundError:
        raise SspError(f"{source}: no such FMU") from None
    except (zipfile.BadZipFile, KeyError) as e:
        raise SspError(f"{source}: not an FMU archive ({e})") from None
    return parse_model_description(xml, source)
