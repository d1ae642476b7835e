"""The study's vocabulary is defined once (:mod:`pushpath.vocabulary`): no other module of
the package spells out the reward conditions, the criteria or the study's agents as a
literal tuple, list or set, or assigns one of the vocabulary's names.

Mappings keyed by the terms (an agent's parameter table, a condition's reward weights) hold
facts about each term, not the list of terms, and are not scanned."""

from __future__ import annotations

import ast
from pathlib import Path

import pushpath
from pushpath import vocabulary

PACKAGE = Path(pushpath.__file__).parent
TERMS = {
    "CONDITIONS": vocabulary.CONDITIONS,
    "CRITERIA": vocabulary.CRITERIA,
    "STUDY_AGENTS": vocabulary.STUDY_AGENTS,
}
NAMES = {n for n in vars(vocabulary) if n.isupper()}


def _modules() -> list[Path]:
    return [p for p in sorted(PACKAGE.rglob("*.py")) if p != PACKAGE / "vocabulary.py"]


def _literal_strings(node: ast.AST) -> frozenset[str] | None:
    """The strings of a tuple, list or set literal made only of strings, else None."""
    if not isinstance(node, ast.Tuple | ast.List | ast.Set) or not node.elts:
        return None
    if not all(isinstance(e, ast.Constant) and isinstance(e.value, str) for e in node.elts):
        return None
    return frozenset(e.value for e in node.elts)


def spelled_out(source: str) -> list[tuple[int, str]]:
    """(line, term) of every literal collection in ``source`` equal to a term's values, and
    of every binding of a vocabulary name."""
    found = []
    for node in ast.walk(ast.parse(source)):
        strings = _literal_strings(node)
        found += [(node.lineno, t) for t, v in TERMS.items() if strings == frozenset(v)]
        if isinstance(node, ast.Assign | ast.AnnAssign):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            found += [(node.lineno, t.id) for t in targets if getattr(t, "id", None) in NAMES]
    return found


def test_a_spelled_out_term_is_found():
    source = (
        "a = ('visual_haptic', 'visual')\n"
        "def f(x):\n    return x in ['nac', 'reinforce']\n"
        "CRITERIA: tuple = ()\n"
        "ok = ('visual', 'other')\n"
    )
    assert sorted(spelled_out(source)) == [(1, "CONDITIONS"), (3, "STUDY_AGENTS"), (4, "CRITERIA")]


def test_no_module_but_the_vocabulary_defines_a_term():
    found = {
        f"{path.relative_to(PACKAGE)}:{line}": term
        for path in _modules()
        for line, term in spelled_out(path.read_text())
    }
    assert found == {}, f"import these from pushpath.vocabulary instead: {found}"
