"""The kernel cache's bookkeeping (``tools/kernel_cache.py``): numba keys a cached kernel on its own
file only, so a kernel compiled against another file keeps that file's old code after it changes;
the cache is refreshed along the core's import graph, and a mutant's copy takes the kernels it does
not touch from the checkout."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import kernel_cache as kc  # noqa: E402

# a core of four modules: leaf <- mid <- top, and alone (imports nothing)
FILES = {
    "leaf.py": "X = 1\n",
    "mid.py": "from eulerdisk.core.leaf import X\n",
    "top.py": "from eulerdisk.core import mid\nimport eulerdisk.core.leaf\n",
    "alone.py": "import math\nfrom eulerdisk.config import Config\n",
}


def _core(tmp_path: Path, files: dict[str, str] = FILES) -> Path:
    core = tmp_path / "core"
    core.mkdir(parents=True)
    for name, text in files.items():
        (core / name).write_text(text)
    return core


def _cache_files(cache: Path, modules: list[str]) -> None:
    cache.mkdir(parents=True, exist_ok=True)
    for m in modules:
        (cache / f"{m}.f-1.py311.nbi").write_text("index")
        (cache / f"{m}.f-1.py311.1.nbc").write_text("data")


def _modules_cached(cache: Path) -> set[str]:
    return {p.name.split(".", 1)[0] for p in cache.iterdir() if p.suffix in (".nbi", ".nbc")}


def test_the_import_graph_of_the_core_is_read_from_its_sources(tmp_path):
    core = _core(tmp_path)
    assert kc.imports(core) == {"leaf": set(), "mid": {"leaf"}, "top": {"mid", "leaf"}, "alone": set()}
    assert kc.affected(core, {"leaf"}) == {"leaf", "mid", "top"}
    assert kc.affected(core, {"mid"}) == {"mid", "top"}
    assert kc.affected(core, {"alone"}) == {"alone"}


def test_the_packages_own_graph_reaches_every_caller_of_a_changed_module():
    """The generated kernels reach every file of the core that calls into them; the DOP853 loop of the
    modes (modal_contact) calls integrate's step, so a change of free.py reaches it too."""
    assert "modal_contact" in kc.affected(kc.CORE, {"free"})
    assert {"stick", "free", "integrate", "outputs", "radau", "contact"} <= kc.affected(kc.CORE, {"_generated"})
    assert kc.affected(kc.CORE, {"outputs"}) == {"outputs"}


def test_refresh_drops_the_changed_module_and_its_importers_and_keeps_the_rest(tmp_path):
    core = _core(tmp_path)
    env_dir = str(tmp_path / "numba")
    cache = kc.cache_dir(core, env_dir)
    _cache_files(cache, ["leaf", "mid", "top", "alone"])
    assert kc.refresh(core, env_dir) == {"leaf", "mid", "top", "alone"}  # no stamp: provenance unknown
    _cache_files(cache, ["leaf", "mid", "top", "alone"])
    assert kc.refresh(core, env_dir) == set()  # stamp matches: nothing dropped
    (core / "mid.py").write_text(FILES["mid.py"] + "Y = 2\n")
    assert kc.refresh(core, env_dir) == {"mid", "top"}
    assert _modules_cached(cache) == {"leaf", "alone"}
    assert json.loads((cache / kc.STAMP).read_text()) == kc.source_hashes(core)


def test_share_copies_only_the_kernels_a_copy_leaves_untouched(tmp_path):
    src = _core(tmp_path / "a")
    src_cache = tmp_path / "a" / "cache"
    _cache_files(src_cache, ["leaf", "mid", "top", "alone"])
    (src_cache / kc.STAMP).write_text(json.dumps(kc.source_hashes(src)))
    dst = _core(tmp_path / "b", {**FILES, "mid.py": FILES["mid.py"] + "Y = 2\n"})
    n, left = kc.share(src, dst, tmp_path / "b" / "cache", src_cache)
    assert left == {"mid", "top"} and n == 4
    assert _modules_cached(tmp_path / "b" / "cache") == {"leaf", "alone"}
    # a source cache older than its own sources is not shared for the modules it may hold stale
    (src / "leaf.py").write_text("X = 3\n")
    n, left = kc.share(src, dst, tmp_path / "c", src_cache)
    assert left == {"leaf", "mid", "top"} and n == 2


_NUMBA_LEAF = "import numba\n\n\n@numba.njit(cache=True)\ndef value():\n    return {}\n"
_NUMBA_TOP = textwrap.dedent("""\
    import numba

    from eulerdisk.core.leaf import value


    @numba.njit(cache=True)
    def twice():
        return 2 * value()
    """)


def _twice(pkg: Path, cache: Path, refresh: bool) -> int:
    code = ("import sys\n"
            + (f"sys.path.insert(0, {str(ROOT / 'tools')!r}); import kernel_cache\n"
               f"kernel_cache.refresh(__import__('pathlib').Path({str(pkg / 'eulerdisk' / 'core')!r}))\n"
               if refresh else "")
            + "from eulerdisk.core.top import twice\nprint(twice())\n")
    env = dict(os.environ, PYTHONPATH=str(pkg), NUMBA_CACHE_DIR=str(cache))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    return int(out.stdout.split()[-1])


@pytest.mark.parametrize("refresh", [False, True])
def test_a_kernel_compiled_against_another_file_is_recompiled_when_that_file_changes(tmp_path, refresh):
    """numba's own cache, alone, keeps the caller's old code (the twin: 2 * 1 after value() became 5);
    refreshed along the import graph, the caller is compiled again (2 * 5)."""
    pkg = tmp_path / "pkg"
    core = pkg / "eulerdisk" / "core"
    core.mkdir(parents=True)
    (pkg / "eulerdisk" / "__init__.py").write_text("")
    (core / "__init__.py").write_text("")
    (core / "leaf.py").write_text(_NUMBA_LEAF.format(1))
    (core / "top.py").write_text(_NUMBA_TOP)
    cache = tmp_path / "numba-cache"
    assert _twice(pkg, cache, refresh) == 2
    (core / "leaf.py").write_text(_NUMBA_LEAF.format(5))
    assert _twice(pkg, cache, refresh) == (10 if refresh else 2)
