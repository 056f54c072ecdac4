"""The .fmu archives: layout, determinism, and agreement with the committed model descriptions."""

from __future__ import annotations

import zipfile

import pytest

from conftest import DIST_DIR, REPO_ROOT

MODELS = ["FlexibleJointPlant", "FlexibleJointController", "FlexibleJointArm2", "FlexibleJointArm2Controller"]


@pytest.mark.parametrize("model", MODELS)
def test_archive_layout_is_deterministic_and_standard(model):
    path = DIST_DIR / f"{model}.fmu"
    assert path.is_file(), f"{path} missing: scripts/build-fmus.sh writes it"
    with zipfile.ZipFile(path) as z:
        infos = z.infolist()
        names = [i.filename for i in infos]
        assert names == sorted(names), "entries are sorted"
        assert set(names) == {"modelDescription.xml", f"binaries/linux64/{model}.so", "documentation/index.html"}
        for i in infos:
            assert not i.filename.startswith(("./", "/")) and "\\" not in i.filename
            assert i.date_time == (1980, 1, 1, 0, 0, 0), f"{i.filename}: fixed timestamp"
        xml = z.read("modelDescription.xml").decode()
        doc = z.read("documentation/index.html").decode()
    committed = next(
        p.read_text()
        for p in (REPO_ROOT / "fmus").glob("*/modelDescription.xml")
        if f'modelName="{model}"' in p.read_text()
    )
    assert xml == committed, "the archive's modelDescription.xml is the committed one"
    assert f'modelIdentifier="{model}"' in xml
    assert "<table>" in doc and ("<h2>Equations</h2>" in doc or "<h2>Law" in doc), (
        "documentation has the equations and variables"
    )


def _glibc_versions(library: bytes, tmp_path) -> list[tuple[int, ...]]:
    import re
    import shutil
    import subprocess

    objdump = shutil.which("objdump")
    assert objdump, "objdump (binutils) is needed to read the binaries' symbol versions"
    so = tmp_path / "lib.so"
    so.write_bytes(library)
    out = subprocess.run([objdump, "-T", str(so)], capture_output=True, text=True, check=True).stdout
    return sorted({tuple(int(x) for x in v.split(".")) for v in re.findall(r"GLIBC_(\d+(?:\.\d+)+)", out)})


@pytest.mark.parametrize("model", MODELS)
def test_binaries_load_on_glibc_2_17(model, tmp_path):
    """scripts/build-fmus.sh links against glibc 2.17's symbols: the FMUs load on older hosts."""
    with zipfile.ZipFile(DIST_DIR / f"{model}.fmu") as z:
        versions = _glibc_versions(z.read(f"binaries/linux64/{model}.so"), tmp_path)
    assert versions, "the binary links glibc"
    assert versions[-1] <= (2, 17), f"needs GLIBC_{'.'.join(map(str, versions[-1]))}"
