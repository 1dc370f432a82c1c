"""The course site (``make docs``): built here at the smoke budget with the tutorials executed.

The build fails on a Sphinx warning, a cell error or a broken relative link (tools/build_docs.py); the link checker
itself is tested on pages made here, so a check that stopped finding broken links would fail.
"""

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import build_docs  # noqa: E402


def _page(path, body):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"<html><body>{body}</body></html>")


def test_link_checker_finds_broken_files_and_anchors(tmp_path):
    _page(tmp_path / "index.html", '<a href="a.html#here">ok</a> <a href="#top">self</a> <p id="top"></p>'
          '<a href="https://example.org/x">external, not followed</a> <img src="_static/logo.png">')
    _page(tmp_path / "a.html", '<h1 id="here">a</h1> <a href="b.html">missing page</a> <a href="index.html#nowhere">bad</a>'
          '<a class="reference internal" href="#id3"><span class="problematic" id="id4">|x|</span></a>')
    bad = build_docs.broken_links(tmp_path)
    assert bad == ["a.html: b.html (no such file)", "a.html: index.html#nowhere (no anchor #nowhere)",
                   "index.html: _static/logo.png (no such file)"]


def test_warnings_other_than_docstring_markup_are_fatal():
    log = "\n".join([
        "/x/hrl_edu/hac.py:docstring of hrl_edu.hac:8: WARNING: Duplicate explicit target name: \"idea\". [docutils]",
        "<unknown>:1: WARNING: duplicate object description of hrl_edu.hac.HAC.levels, other instance in api",
        "/x/index.md:12: WARNING: toctree contains reference to nonexisting document 'tutorials/09' [toc.not_readable]",
        "/x/tutorials/01.ipynb:3: WARNING: Non-consecutive header level increase; H1 to H3 [myst.header]",
        "   a continuation line of the message above",
    ])
    fatal, markup = build_docs.classify(log)
    assert len(markup) == 2 and len(fatal) == 2 and "nonexisting document" in fatal[0]


@pytest.mark.slow
def test_site_builds_at_smoke_with_tutorials_api_and_guide(course_build, tmp_path, monkeypatch):
    monkeypatch.setenv("HRL_EDU_BUDGET", "smoke")
    # tests/test_coursework.py has run every student notebook at the smoke budget in this session (same worker,
    # earlier file) and kept the executed copies: the site renders those. Run alone, the build executes them itself.
    executed = course_build / "executed"
    reuse = all((executed / "student" / p.name).exists() for p in (course_build / "student").glob("*.ipynb"))
    index = build_docs.build(tmp_path / "site", execute=not reuse, budget="smoke",
                             assignments_dir=executed if reuse else course_build)
    site = index.parent
    for page in ("instructor_guide.html", "reference.html", "api.html", "tutorials/00_setup_and_rendering.html",
                 "tutorials/08_hsac_dcl.html", "tutorials/10_bring_your_own_task.html", "api/hrl_edu.exercises.html",
                 "api/hrl_edu.envs.adapter.html", "api/hrl_edu.envs.robotics.html"):
        assert (site / page).exists(), f"{page} missing from the site"
    api = (site / "api" / "hrl_edu.exercises.html").read_text() + (site / "api" / "hrl_edu.widgets.html").read_text()
    assert "check_td_target" in api and "figure_slider" in api, "the API reference is made from the docstrings"
    t01 = (site / "tutorials" / "01_goal_conditioned_rl.html").read_text()
    assert "not solved yet" in t01, "the tutorial pages are executed (their checks printed)"
    assert "BEGIN SOLUTION" not in t01 and "reward + gamma * (1.0 - terminated) * q_next" not in t01, "no answers on the site"
    assert "<img" in (site / "tutorials" / "03_hierarchical_actor_critic.html").read_text(), "plots are on the pages"
    assert build_docs.broken_links(site) == []
    assert_works_offline(site)


def assert_works_offline(site):
    """Every script, style sheet and image of every page comes from the site itself: MathJax and the widget renderer
    included (a CDN would leave the maths raw and the slider figures blank with the network off)."""
    import re

    remote = []
    for page in site.rglob("*.html"):
        for tag, url in re.findall(r'<(script|link|img)\b[^>]*?(?:src|href)="((?:https?:)?//[^"]+)"', page.read_text()):
            if tag != "link" or "stylesheet" in url or url.endswith(".css"):
                remote.append(f"{page.relative_to(site)}: <{tag}> {url}")
    assert not remote, "pages load from the network:\n" + "\n".join(remote[:10])
    assert (site / "_static" / "mathjax" / "tex-chtml.js").exists(), "MathJax is not in the site"
    guide = (site / "instructor_guide.html").read_text()
    assert "_static/mathjax/tex-chtml.js" in (site / "tutorials" / "09_reading_a_failing_run.html").read_text() + guide
    t08 = (site / "tutorials" / "08_hsac_dcl.html").read_text()
    assert "hrl-widgets.js" in t08 and "application/vnd.jupyter.widget-state+json" in t08, "no widget state or renderer"


def test_offline_check_finds_a_cdn_script(tmp_path):
    (tmp_path / "_static" / "mathjax").mkdir(parents=True)
    (tmp_path / "_static" / "mathjax" / "tex-chtml.js").write_text("")
    _page(tmp_path / "a.html", '<script src="https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-chtml.js"></script>')
    with pytest.raises(AssertionError, match="pages load from the network"):
        assert_works_offline(tmp_path)
