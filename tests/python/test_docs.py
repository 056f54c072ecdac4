"""The documentation in docs/ is current: the generated variable tables match the committed model
descriptions (which cargo tests tie to the Rust variable tables), and every section of
docs/model.md that the code cites exists."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from conftest import FMUS

ROOT = Path(__file__).resolve().parents[2]


def test_variables_page_is_generated_from_the_committed_descriptions():
    done = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "variable-docs.py"), "--check"], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr


def test_variables_page_lists_every_variable_of_every_fmu():
    page = (ROOT / "docs" / "variables.md").read_text(encoding="utf-8")
    descriptions = sorted((ROOT / "fmus").glob("*/modelDescription.xml"))
    assert descriptions, "no committed model description under fmus/"
    for xml in descriptions:
        text = xml.read_text(encoding="utf-8")
        model = re.search(r'modelName="([^"]+)"', text).group(1)
        names = re.findall(r'<ScalarVariable name="([^"]+)"', text)
        section = page.split(f"## {model}\n", 1)[1].split("\n## ", 1)[0]
        missing = [n for n in names if f"| `{n}` |" not in section]
        assert names and not missing, f"{model}: {missing}"


def test_cited_sections_of_the_model_page_exist():
    sections = set(re.findall(r"^## (\d+)\.", (ROOT / "docs" / "model.md").read_text(encoding="utf-8"), re.M))
    cited = set()
    fmu_sources = {*ROOT.glob("fmu-*/src/*.rs"), *(p for f in FMUS for p in f.crate_dir.glob("src/**/*.rs"))}
    for path in [
        *ROOT.glob("python/**/*.py"),
        *sorted(fmu_sources),  # wherever the registered FMU crates live
        *ROOT.glob("tests/**/*.py"),
        ROOT / "README.md",
    ]:
        cited |= set(re.findall(r"docs/model\.md §(\d+)", path.read_text(encoding="utf-8")))
    assert cited <= sections, f"cited but missing: {sorted(cited - sections)}"
