"""The documentation holds together: links and images resolve, the README's quickstart runs as
written, figures stay small, and nothing points outside the repository."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PAGES = sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md"]
FENCE = re.compile(r"^```.*?^```", flags=re.S | re.M)
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def _prose(text: str) -> str:
    """Markdown without fenced blocks and code spans (their brackets are not links)."""
    return re.sub(r"`[^`\n]*`", "", FENCE.sub("", text))


def _slug(heading: str) -> str:
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def _anchors(page: Path) -> set[str]:
    seen: dict[str, int] = {}
    out = set()
    for line in FENCE.sub("", page.read_text(encoding="utf-8")).splitlines():
        m = re.match(r"#{1,6}\s+(.*)", line)
        if m:
            s = _slug(m.group(1))
            n = seen.get(s, 0)
            seen[s] = n + 1
            out.add(s if n == 0 else f"{s}-{n}")
    return out


def _links(page: Path) -> list[str]:
    return LINK.findall(_prose(page.read_text(encoding="utf-8")))


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_and_image_resolves(page):
    links = _links(page)
    assert links, f"{page}: no links found"
    bad = []
    for target in links:
        if re.match(r"[a-z]+:", target):  # http:, https:, mailto:
            continue
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        if not dest.exists():
            bad.append(f"{target}: no such file")
        elif not dest.resolve().is_relative_to(ROOT):
            bad.append(f"{target}: outside the repository")
        elif anchor and dest.suffix == ".md" and anchor not in _anchors(dest):
            bad.append(f"{target}: no heading with anchor #{anchor} in {dest.name}")
    assert not bad, f"{page.relative_to(ROOT)}: " + "; ".join(bad)


def test_docs_embed_every_figure_and_figures_stay_small():
    figures = sorted((ROOT / "docs" / "figures").glob("*.png"))
    assert figures
    embedded = {
        (page.parent / t).resolve()
        for page in PAGES
        for t in re.findall(r"!\[[^\]]*\]\(([^)\s]+)\)", _prose(page.read_text(encoding="utf-8")))
    }
    for png in figures:
        assert png.resolve() in embedded, f"{png.name} is not shown on any page"
        assert png.stat().st_size < 150_000, f"{png.name}: {png.stat().st_size} bytes"


def _quickstart() -> str:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("## Quickstart", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)\n```", section, flags=re.S)
    assert len(blocks) == 1
    return blocks[0]


def test_readme_quickstart_is_five_lines_and_prints_a_db_figure(tmp_path):
    code = _quickstart()
    assert len(code.splitlines()) == 5
    # As a user runs it: a fresh interpreter, in a folder of their own.
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH")]))
    run = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600
    )
    assert run.returncode == 0, run.stderr
    m = re.search(r"(-?\d+(?:\.\d+)?) dB", run.stdout)
    assert m, run.stdout
    # FxLMS at idle: far beyond the published 20 dB (docs/control.md has the benchmark).
    assert float(m.group(1)) > 20.0, run.stdout


# Spelled in parts, so that this file does not match itself.
FORBIDDEN = ("DESIGN" + ".md", ".." + "/shared")
SKIP_DIRS = {".git", ".venv", "__pycache__", ".pytest_cache", ".hypothesis", ".ruff_cache"}


def _repository_files():
    for dirpath, dirnames, filenames in os.walk(ROOT):
        dirnames[:] = [d for d in dirnames if d not in SKIP_DIRS and not d.endswith(".egg-info")]
        for name in filenames:
            yield Path(dirpath) / name


def test_nothing_in_the_repository_points_to_notes_outside_it():
    hits = []
    for path in _repository_files():
        try:
            text = path.read_bytes()
        except OSError:
            continue
        for i, line in enumerate(text.splitlines(), 1):
            if any(f.encode() in line for f in FORBIDDEN):
                hits.append(f"{path.relative_to(ROOT)}:{i}")
    assert not hits, "references outside the repository: " + ", ".join(hits)
