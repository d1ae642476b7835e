"""Compositions kept on disk, so that every process of a run (notebook kernels, workers, Hydra
jobs, the tests' subprocesses) composes a given config once, not once each.

Hydra's composition of this tree costs about 0.4 s of CPU; the pipeline and the test suite
compose the same override lists in many processes. An entry is keyed by everything a
composition is made of, so it is never stale (another input is another file):

- the override list;
- every file under the config folder (path and content);
- every entry of Hydra's ConfigStore it can use (every group's, and the top-level ones
  config.yaml or a group's file names): its path, its node as YAML, and the source file
  of every dataclass in it (a schema edited in code is another key);
- the code that composes (this package's files) and the versions of Python, Hydra and
  OmegaConf.

An entry is written to a temporary file and renamed; one that cannot be read is composed
again. ``$PUSHPATH_COMPOSE_CACHE=0`` turns the cache off. A ConfigStore node whose
dataclass has no source file (made at run time) is never kept.
"""

from __future__ import annotations

import hashlib
import inspect
import os
import pickle
import sys
from pathlib import Path

import hydra
import omegaconf
from omegaconf import DictConfig, ListConfig, OmegaConf

from .paths import cache_dir
from .store import store_entries

SWITCH = "PUSHPATH_COMPOSE_CACHE"
"""Set to 0 to compose every config afresh (in each process)."""
PACKAGE_DIR = Path(__file__).resolve().parent

_digests: dict[tuple, str | None] = {}


def folder() -> Path:
    """Where entries live: ``<cache>/compose`` (``$PUSHPATH_CACHE``, default ``.cache/``)."""
    return cache_dir() / "compose"


def enabled() -> bool:
    return os.environ.get(SWITCH, "1") != "0"


def key(overrides: list[str], conf_dir: Path, tree_state: tuple, store_state: tuple) -> str | None:
    """The entry name of a composition, or None when it must not be kept.

    ``tree_state``/``store_state``: the loader's cheap identities of the config folder and of
    the ConfigStore; their content digests are worked out once per identity and process.
    """
    tree, named = _memo(("tree", tree_state), lambda: _read_tree(conf_dir, tree_state))
    store = _memo(("store", store_state, tree), lambda: _store_digest(named))
    code = _memo(("code",), _code_digest)
    if store is None:
        return None
    digest = hashlib.sha256()
    for part in (repr(list(overrides)), str(conf_dir.resolve()), tree, store, code):
        digest.update(part.encode())
        digest.update(b"\0")
    return digest.hexdigest()[:32]


def load(name: str) -> DictConfig | None:
    """The kept composition ``name``, or None (none kept, or unreadable)."""
    path = folder() / f"{name}.pkl"
    try:
        with path.open("rb") as stream:
            cfg = pickle.load(stream)
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError):
        return None
    return cfg if isinstance(cfg, DictConfig) else None


def keep(name: str, cfg: DictConfig) -> None:
    """Keep ``cfg`` as ``name`` (write, then rename); a folder that cannot be written keeps
    nothing."""
    path = folder() / f"{name}.pkl"
    partial = path.with_suffix(f".{os.getpid()}.partial")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with partial.open("wb") as stream:
            pickle.dump(cfg, stream, protocol=pickle.HIGHEST_PROTOCOL)
        partial.replace(path)
    except OSError:
        partial.unlink(missing_ok=True)


def _memo(identity: tuple, compute):
    if identity not in _digests:
        _digests[identity] = compute()
    return _digests[identity]


def _read_tree(conf_dir: Path, tree_state: tuple) -> tuple[str, str]:
    """Each file under the config folder read once: the digest of every file (path and
    content), and the text of those a composition of ``config`` reads (config.yaml and the
    groups', not the other apps' primary configs beside it)."""
    digest, used = hashlib.sha256(), []
    for name, _, _ in tree_state:
        path = Path(name)
        content = path.read_bytes()
        digest.update(str(path.relative_to(conf_dir)).encode())
        digest.update(hashlib.sha256(content).digest())
        if path.parent != conf_dir or path.name == "config.yaml":
            used.append(content.decode(errors="replace"))
    return digest.hexdigest(), "\n".join(used)


def _code_digest() -> str:
    digest = hashlib.sha256(f"{sys.version}|{hydra.__version__}|{omegaconf.__version__}".encode())
    for path in sorted(PACKAGE_DIR.glob("*.py")):
        digest.update(path.name.encode())
        digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest()


def _store_digest(conf_text: str) -> str | None:
    """The path, YAML and dataclass sources of every ConfigStore entry a composition of the
    config folder can use: every group's, and the top-level ones config.yaml or a group's
    file names (the others are other apps' primary configs, stored when their module is
    imported); None if a dataclass has no source file."""
    digest = hashlib.sha256()
    sources: set[str] = set()
    for path, entry in store_entries():
        if "/" not in path and path.removesuffix(".yaml") not in conf_text:
            continue  # another app's primary config
        node = entry.node
        digest.update(f"{path}|{entry.package}|{OmegaConf.to_yaml(node)}".encode())
        for kind in sorted(_dataclasses(node), key=lambda k: (k.__module__, k.__qualname__)):
            source = _source_file(kind)
            if source is None:
                return None
            digest.update(f"{kind.__module__}.{kind.__qualname__}".encode())
            sources.add(source)
    for source in sorted(sources):
        digest.update(hashlib.sha256(Path(source).read_bytes()).digest())
    return digest.hexdigest()


def _source_file(kind: type) -> str | None:
    """The file that defines ``kind`` at its module's top level, or None (made at run time,
    or inside a function: its source cannot say what it is)."""
    found = sys.modules.get(kind.__module__)
    for part in kind.__qualname__.split("."):
        found = getattr(found, part, None)
    if found is not kind:
        return None
    try:
        source = inspect.getsourcefile(kind)
    except (TypeError, OSError):  # a built-in module's, or one of ``python -c``'s __main__
        return None
    return source if source and Path(source).is_file() else None


def _dataclasses(node) -> set[type]:
    """The dataclass types of ``node`` and of every config node inside it."""
    found, stack = set(), [node]
    while stack:
        current = stack.pop()
        if isinstance(current, DictConfig):
            kind = OmegaConf.get_type(current)
            if kind is not None and kind is not dict:
                found.add(kind)
            stack.extend(current._get_node(k) for k in current.keys())
        elif isinstance(current, ListConfig):
            stack.extend(current._get_node(i) for i in range(len(current)))
    return found
