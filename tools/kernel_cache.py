"""numba's cache of the compiled core (``src/eulerdisk/core``), made safe to keep and to share.

numba keys a cached kernel on the source of *its own* file (a hash of the file's text) and the
function's bytecode, not on the files it calls into: a kernel of ``core/integrate.py`` compiled
against ``core/free.py`` keeps the old ``free.py`` code after ``free.py`` is edited (numba issue
#6845).  The package's users never edit its files, but its developers and its mutation checks
(``tools/mutants.py``, which patches one file of a copy) do.  This module closes the gap with the
import graph of the core, read from the sources (no import, no numba):

- ``refresh(core)`` (``tests/conftest.py`` at the start of every pytest session, ``make warm``):
  a stamp in the cache folder holds each core file's hash at the time its kernels were compiled;
  the kernels of every file that changed since, and of every file that imports one of them
  (transitively), are deleted, the others are kept.
- ``share(src_core, dst_core, dst_cache, changed)``: copies the compiled kernels of one tree into
  the cache of a copy of it (a mutant's), except those of the changed files and of the files that
  import them: the kernels a mutant does not touch are not compiled again.

A file of the core whose jitted code calls another one always imports it (numba resolves the
callee as a global at compile time); no jitted function here takes a function as an argument, so
the import graph is the complete dependency graph of the compiled code.
"""

from __future__ import annotations

import ast
import hashlib
import json
import os
import shutil
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CORE = ROOT / "src" / "eulerdisk" / "core"
STAMP = "eulerdisk-kernel-sources.json"
PACKAGE = "eulerdisk.core"


def cache_dir(core: Path, numba_cache_dir: str | None = None) -> Path:
    """Where numba caches the kernels of ``core``: ``$NUMBA_CACHE_DIR/core_<sha1 of the folder>``
    (numba's user-provided locator) when that is set, else ``core/__pycache__`` (its in-tree one)."""
    numba_cache_dir = os.environ.get("NUMBA_CACHE_DIR") if numba_cache_dir is None else numba_cache_dir
    if numba_cache_dir:
        folder = os.path.abspath(core)
        return Path(numba_cache_dir) / f"{os.path.basename(folder)}_{hashlib.sha1(folder.encode()).hexdigest()}"
    return Path(core) / "__pycache__"


def _module_names(core: Path) -> list[str]:
    return sorted(p.stem for p in Path(core).glob("*.py"))


def imports(core: Path) -> dict[str, set[str]]:
    """Each core module's direct imports of other core modules (``from eulerdisk.core.x import``,
    ``from eulerdisk.core import x``, ``import eulerdisk.core.x``, relative imports)."""
    names = set(_module_names(core))
    graph: dict[str, set[str]] = {}
    for name in names:
        deps: set[str] = set()
        for node in ast.walk(ast.parse((Path(core) / f"{name}.py").read_text())):
            if isinstance(node, ast.ImportFrom):
                mod = node.module or ""
                if node.level:  # relative: from . import x / from .x import y
                    base = mod.split(".")[0] if mod else ""
                    targets = [base] if base else [a.name for a in node.names]
                elif mod == PACKAGE:
                    targets = [a.name for a in node.names]
                elif mod.startswith(PACKAGE + "."):
                    targets = [mod[len(PACKAGE) + 1:].split(".")[0]]
                else:
                    targets = []
            elif isinstance(node, ast.Import):
                targets = [a.name[len(PACKAGE) + 1:].split(".")[0] for a in node.names
                           if a.name.startswith(PACKAGE + ".")]
            else:
                continue
            deps.update(t for t in targets if t in names and t != name)
        graph[name] = deps
    return graph


def affected(core: Path, changed: set[str]) -> set[str]:
    """The changed modules and every module that imports one of them, directly or not: the
    modules whose compiled kernels may contain changed code."""
    graph = imports(core)
    out = set(changed)
    grew = True
    while grew:
        grew = False
        for name, deps in graph.items():
            if name not in out and deps & out:
                out.add(name)
                grew = True
    return out


def source_hashes(core: Path) -> dict[str, str]:
    """sha256 of each core module's text (what numba's own stamp hashes)."""
    return {n: hashlib.sha256((Path(core) / f"{n}.py").read_bytes()).hexdigest() for n in _module_names(core)}


def _cached_files(cache: Path, modules: set[str] | None = None) -> list[Path]:
    """The numba index and data files in ``cache`` (``<module>.<qualname>-<line>.pyXY[.k].nbi|nbc``),
    all of them or those of ``modules``."""
    if not cache.is_dir():
        return []
    files = [p for p in cache.iterdir() if p.suffix in (".nbi", ".nbc")]
    return [p for p in files if modules is None or p.name.split(".", 1)[0] in modules]


def refresh(core: Path = CORE, numba_cache_dir: str | None = None) -> set[str]:
    """Delete the cached kernels that may hold code older than the sources; returns the modules
    whose kernels were deleted.  A cache without a stamp (compiled before this module existed, or
    by hand) is taken as stale as a whole; the stamp is written afresh either way."""
    cache = cache_dir(core, numba_cache_dir)
    now = source_hashes(core)
    try:
        then = json.loads((cache / STAMP).read_text())
    except (OSError, ValueError):
        then = None
    if then is None:
        stale = set(now)
    else:
        stale = affected(core, {n for n in now if then.get(n) != now[n]})
    removed = set()
    for p in _cached_files(cache, stale):
        removed.add(p.name.split(".", 1)[0])
        p.unlink(missing_ok=True)
    if cache.is_dir() or os.access(Path(core), os.W_OK):
        cache.mkdir(parents=True, exist_ok=True)
        tmp = cache / (STAMP + f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(now, indent=1, sort_keys=True))
        os.replace(tmp, cache / STAMP)
    return removed


def share(src_core: Path, dst_core: Path, dst_cache: Path, src_cache: Path | None = None) -> tuple[int, set[str]]:
    """Copy the kernels compiled for ``src_core`` into ``dst_cache``, the cache of a copy
    ``dst_core`` of it, for the modules the copy did not change (and that import no changed one).
    Only a cache whose stamp matches ``src_core``'s sources is shared.  Returns the number of files
    copied and the modules left to compile."""
    src_cache = cache_dir(src_core) if src_cache is None else src_cache
    src_now, dst_now = source_hashes(src_core), source_hashes(dst_core)
    try:
        stamp = json.loads((src_cache / STAMP).read_text())
    except (OSError, ValueError):
        return 0, set(dst_now)
    # what the source cache was compiled from must be the source tree as it is (else: stale)
    fresh = {n for n in src_now if stamp.get(n) == src_now[n]}
    changed = {n for n in dst_now if dst_now[n] != src_now.get(n) or n not in fresh}
    left = affected(dst_core, changed)
    dst_cache.mkdir(parents=True, exist_ok=True)
    copied = 0
    for p in _cached_files(src_cache, set(dst_now) - left):
        shutil.copy2(p, dst_cache / p.name)
        copied += 1
    # the stamp names the sources every kernel cached here is compiled from: the copied ones', and the
    # copy's own for those compiled later (none of the modules left to compile has a file here yet)
    (dst_cache / STAMP).write_text(json.dumps(dst_now, indent=1, sort_keys=True))
    return copied, left


if __name__ == "__main__":
    import sys

    gone = refresh()
    print(f"kernel cache {cache_dir(CORE)}: " + (f"dropped the stale kernels of {sorted(gone)}" if gone
                                                 else "up to date with the sources"), file=sys.stderr)
