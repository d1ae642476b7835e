"""The README and docs/ stand alone: every relative link lands on a file of the repo (and on a
heading, where it names one), and nothing points outside the repo."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PAGES = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
OUTSIDE = "/".join(("..", "shared"))
"""The folder beside the repo that held the design once; a clone does not have it."""


def heading_anchors(page: Path) -> set[str]:
    """GitHub's anchors of ``page``'s headings: lower case, punctuation dropped, spaces to '-'."""
    anchors = set()
    for line in page.read_text().splitlines():
        if match := re.match(r"#{1,6}\s+(.*)", line):
            title = re.sub(r"[^\w\- ]", "", match.group(1).strip().lower())
            anchors.add(title.replace(" ", "-"))
    return anchors


def relative_links(page: Path) -> list[str]:
    """The links of ``page`` that are not web addresses or mail."""
    text = re.sub(r"```.*?```", "", page.read_text(), flags=re.S)  # code blocks hold no links
    return [t for t in LINK.findall(text) if not re.match(r"[a-z]+:", t)]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(REPO).as_posix())
def test_relative_links_land_in_the_repo(page):
    broken = []
    for target in relative_links(page):
        path, _, anchor = target.partition("#")
        resolved = (page.parent / path).resolve() if path else page
        if not resolved.is_relative_to(REPO) or not resolved.exists():
            broken.append(target)
        elif anchor and resolved.suffix == ".md" and anchor not in heading_anchors(resolved):
            broken.append(target)
    assert not broken, f"{page.name}: links to nothing in the repo: {broken}"


def test_heading_anchors_follow_github(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("# Other machines\n\ntext\n## A fair comparison (issue 20): `w`\n")
    assert heading_anchors(page) == {"other-machines", "a-fair-comparison-issue-20-w"}


def test_the_readme_links_into_docs():
    targets = {link.partition("#")[0] for link in relative_links(REPO / "README.md")}
    assert {"docs/study.md", "docs/design.md", "docs/results.md"} <= targets


def test_no_file_of_the_repo_points_to_the_design_outside_it():
    listed = subprocess.run(
        ["git", "grep", "-l", "-I", "-F", OUTSIDE],
        cwd=REPO,
        capture_output=True,
        text=True,
    )
    assert listed.returncode in (0, 1), listed.stderr  # 1: no match
    offenders = listed.stdout.split()
    assert not offenders, f"these cite {OUTSIDE}, which a clone does not have: {offenders}"
