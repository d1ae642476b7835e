"""docs/extending.md's worked examples run as written, each in a fresh process."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PAGE = REPO / "docs" / "extending.md"


def examples() -> dict[str, str]:
    """Section title -> the section's python blocks, joined."""
    sections = re.split(r"^## ", PAGE.read_text(), flags=re.M)[1:]
    found = {}
    for section in sections:
        title, body = section.split("\n", 1)
        blocks = re.findall(r"```python\n(.*?)```", body, flags=re.S)
        if blocks:
            found[title.strip()] = "\n".join(blocks)
    return found


def test_the_page_has_its_three_examples():
    assert list(examples()) == ["A new agent", "A new simulator", "A new sweep axis"]


@pytest.mark.slow
@pytest.mark.parametrize("title", list(examples()))
def test_example_runs(title):
    done = subprocess.run(
        [sys.executable, "-c", examples()[title]],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, f"{title}:\n{done.stderr[-3000:]}"
    assert done.stdout.strip(), "the example prints what it made"
