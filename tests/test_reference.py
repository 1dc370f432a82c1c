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


#: markdown files the project writes (tools/grade.py's per-student feedback), not pages it ships
GENERATED = {"summary.md"}


def test_every_cited_markdown_page_is_in_the_repository():
    """A markdown page cited by name (a reference, a README) must be a file of the project. A citation of a
    page that is not here sends a reader nowhere."""
    here = {p.name for p in ROOT.rglob("*.md") if ".venv" not in p.parts and "build" not in p.parts}
    here |= GENERATED
    bad = []
    for path in FILES:
        text = path.read_text(errors="replace")
        for m in re.finditer(r"(?<![\w/.:-])((?:[\w.-]+/)*([A-Za-z][\w-]*\.md))\b", text):  # not inside a URL
            if m.group(2) not in here:
                bad.append(f"{path.relative_to(ROOT)}: {m.group(1)}")
    assert not bad, f"these cite pages the repository does not have: {sorted(set(bad))}"
