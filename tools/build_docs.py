"""Build the course site: ``python tools/build_docs.py [--out build/site] [--no-execute]``.

Sphinx with myst-nb renders ``docs/`` (the instructor guide, the reference page, the API reference from the
docstrings) and the tutorials. The tutorial pages are the *student* versions made by tools/assignments.py (answers
stay with the instructor), executed at the budget in ``HRL_EDU_BUDGET`` (``make docs`` publishes at
``standard``; CI builds at ``smoke``) so the pages show their plots and videos. The build fails on any Sphinx warning
(a broken cross-reference, a missing page, a notebook problem), on a cell error, and on a broken link: every relative
link and anchor of the written HTML is checked after the build (external links are not followed: the build needs no
network). Warnings are errors, those about the reST markup inside a docstring included (they are listed apart).
"""

from __future__ import annotations

import argparse
import html.parser
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from urllib.parse import unquote, urlsplit

sys.path.insert(0, str(Path(__file__).resolve().parent))
import assignments  # noqa: E402

ROOT = assignments.ROOT


class _Links(html.parser.HTMLParser):
    """The links and ids of a page. A link around docutils' "problematic" span (the mark of bad reST in a docstring,
    pointing at a system message the page does not show) is left out: it is a docstring markup warning."""

    def __init__(self):
        super().__init__()
        self.links, self.ids, self._open_a = [], set(), None

    def handle_endtag(self, tag):
        if tag == "a":
            self._open_a = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "a":
            self._open_a = len(self.links) if a.get("href") else None
        if tag == "span" and "problematic" in (a.get("class") or "").split() and self._open_a is not None:
            self.links[self._open_a] = None
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "a" and a.get("name"):
            self.ids.add(a["name"])
        for key in ("href", "src"):
            if a.get(key) and tag in ("a", "img", "link", "script", "source", "video"):
                self.links.append(a[key])


def _parse(path: Path) -> _Links:
    p = _Links()
    p.feed(path.read_text(errors="replace"))
    return p


def broken_links(site: Path) -> list[str]:
    """Relative links (files and #anchors) of every HTML page under ``site`` that point nowhere."""
    parsed, bad = {}, []
    pages = sorted(site.rglob("*.html"))
    for page in pages:
        parsed[page] = _parse(page)
    for page in pages:
        for link in parsed[page].links:
            if link is None:
                continue
            parts = urlsplit(link)
            if parts.scheme or link.startswith(("//", "data:", "mailto:", "javascript:")):
                continue
            target = page if not parts.path else (page.parent / unquote(parts.path)).resolve()
            if target.is_dir():
                target = target / "index.html"
            if not target.exists():
                bad.append(f"{page.relative_to(site)}: {link} (no such file)")
                continue
            if parts.fragment and target.suffix == ".html":
                ids = parsed[target].ids if target in parsed else _parse(target).ids
                if unquote(parts.fragment) not in ids:
                    bad.append(f"{page.relative_to(site)}: {link} (no anchor #{parts.fragment})")
    return bad


#: warnings about the reST markup of a docstring: listed apart, and fatal like every other warning
DOCSTRING_MARKUP = ("docstring of ", "duplicate object description of hrl_edu.")


def classify(log: str) -> tuple[list[str], list[str]]:
    """Split Sphinx's warning log into (fatal, docstring markup) messages, one line each."""
    fatal, markup = [], []
    for line in log.splitlines():
        if "WARNING:" not in line and "ERROR:" not in line and "CRITICAL:" not in line:
            continue   # continuation lines of a multi-line message
        (markup if any(m in line for m in DOCSTRING_MARKUP) else fatal).append(line.strip())
    return fatal, markup


def build(out: Path, execute: bool = True, budget: str | None = None, assignments_dir: Path | None = None) -> Path:
    """Build the site into ``out``; returns the path of its index page. Raises SystemExit on any failure.

    ``assignments_dir``: a folder made by tools/assignments.py to take the student notebooks from (default: make one).
    """
    out = Path(out).resolve()
    src = out.parent / (out.name + "-src")
    shutil.rmtree(src, ignore_errors=True)
    shutil.rmtree(out, ignore_errors=True)
    shutil.copytree(ROOT / "docs", src)
    if assignments_dir is None:
        built = assignments.build(src / "_assignments")
    else:
        built = {p.stem: p for p in sorted((Path(assignments_dir) / "student").glob("*.ipynb"))}
        if not built:
            raise SystemExit(f"{assignments_dir} holds no student notebooks (build them with tools/assignments.py)")
    (src / "api").mkdir()
    for line in (src / "api.md").read_text().splitlines():   # one page per module listed in api.md's toctree
        if line.startswith("api/"):
            module = line[4:].strip()
            title = f"``{module}``"   # an .rst page: it gets conf.py's rst_prolog, and no Markdown heading anchors
            (src / "api" / f"{module}.rst").write_text(f"{title}\n{'=' * len(title)}\n\n.. automodule:: {module}\n")
    (src / "tutorials").mkdir()
    for name, student in built.items():
        shutil.copy(student, src / "tutorials" / f"{name}.ipynb")
    with tempfile.TemporaryDirectory(prefix="hrl-edu-docs-") as tmp:
        # no MPLBACKEND here: the kernels keep the inline backend, so the pages get their plots
        env = assignments.tool_env(HRL_EDU_OUT=tmp, HRL_EDU_DOCS_EXECUTE="force" if execute else "off")
        env.pop("MPLBACKEND", None)
        if budget:
            env["HRL_EDU_BUDGET"] = budget
        env.setdefault("HRL_EDU_BUDGET", "standard")
        warnings = src / "warnings.log"
        cmd = [sys.executable, "-m", "sphinx", "-b", "html", "--keep-going", "-q", "-w", str(warnings), str(src), str(out)]
        print(f"building the site at HRL_EDU_BUDGET={env['HRL_EDU_BUDGET']} ({'executing' if execute else 'not executing'} "
              "the tutorials) ...", flush=True)
        proc = subprocess.run(cmd, env=env)
    if proc.returncode != 0:
        raise SystemExit(f"sphinx failed (exit {proc.returncode}): see the warnings and errors above")
    fatal, markup = classify(warnings.read_text() if warnings.exists() else "")
    if markup:
        raise SystemExit(f"{len(markup)} docstring markup warnings (reST in the library's docstrings):\n  "
                         + "\n  ".join(markup))
    if fatal:
        raise SystemExit("the site has errors (broken references, notebook problems, ...):\n  " + "\n  ".join(fatal))
    bad = broken_links(out)
    if bad:
        raise SystemExit("broken links in the site:\n  " + "\n  ".join(bad))
    return out / "index.html"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "build" / "site", help="output folder (default build/site)")
    ap.add_argument("--no-execute", action="store_true", help="render the tutorials without running them")
    ap.add_argument("--budget", default=None, help="HRL_EDU_BUDGET for the executed tutorials (default: the environment's, else standard)")
    ap.add_argument("--assignments", type=Path, default=None, help="reuse the student notebooks of a tools/assignments.py build")
    args = ap.parse_args(argv)
    index = build(args.out, execute=not args.no_execute, budget=args.budget, assignments_dir=args.assignments)
    print(f"site written: {index}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
