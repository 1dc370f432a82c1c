"""docs/reference.md: every citation of it names a section it has, and nothing cites a file the project lacks."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FILES = [p for d in ("hrl_edu", "tests", "tutorials", "tools", "docs") for p in (ROOT / d).rglob("*")
         if p.suffix in (".py", ".ipynb", ".xml", ".md") and p.is_file()] + [ROOT / "README.md"]


def test_every_cited_section_exists():
    text = (ROOT / "docs" / "reference.md").read_text()
    sections = set(re.findall(r"^#{2,3} (\d+[a-z]?)\.", text, flags=re.M))
    assert {"1a", "1b", "1c", "1d", "2", "3", "4"} <= sections
    cited = []
    for path in FILES:
        for m in re.finditer(r"docs/reference\.md`*,? sections? (\d+[a-z]?)(?:-(\d+))?", path.read_text(errors="replace")):
            cited.append((path.name, m.group(1)))
            assert m.group(1) in sections, f"{path.relative_to(ROOT)} cites docs/reference.md section {m.group(1)}, which it lacks"
    assert len(cited) >= 10, f"only {len(cited)} citations found: is the pattern still matching?"


def test_no_file_cites_the_missing_algorithms_page():
    here = Path(__file__).name
    bad = [str(p.relative_to(ROOT)) for p in FILES if p.name != here and "ALGORITHMS.md" in p.read_text(errors="replace")]
    assert not bad, f"these cite ALGORITHMS.md, which is not in the repository: {bad}"
