"""The kernel cache (hopsim.hybrid.kernel_cache): kernels compile once per
machine, keys follow every bound source file, concurrent fills and unusable
folders are harmless."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from hopsim.hybrid import compiled, kernel_cache, kernel_template

# A new process: run the SLIP for 1 s and report the kernel's cache statistics.
CHILD = """
import json
from hopsim import SLIP, simulate
from hopsim.hybrid.compiled import build_kernel
model = SLIP()
tr = simulate(model, t_end=1.0)
stats = build_kernel(model.system).stats
print(json.dumps({
    "hits": sum(stats.cache_hits.values()),
    "misses": sum(stats.cache_misses.values()),
    "t": tr.t_final,
    "y": tr.y[-1].tolist(),
}))
"""

# A tiny template: compiles in a fraction of a second.
TINY = """
from numba import njit

# --- bindings
F = None
SCALE = 1.0
CACHE = False
# --- end of bindings


@njit(cache=CACHE)
def apply(k, y, p):
    return SCALE * F(k, y, p)
"""


def _child(folder: Path) -> subprocess.Popen:
    env = {**os.environ, kernel_cache.ENV_VAR: str(folder)}
    return subprocess.Popen(
        [sys.executable, "-c", CHILD], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )


def _result(proc: subprocess.Popen) -> dict:
    out, err = proc.communicate(timeout=900)
    assert proc.returncode == 0, err.decode()
    return json.loads(out.decode().strip().splitlines()[-1])


@pytest.fixture
def tiny(tmp_path, monkeypatch):
    """The tiny template as an importable module."""
    (tmp_path / "tiny_template.py").write_text(TINY)
    monkeypatch.syspath_prepend(str(tmp_path))
    import tiny_template

    yield tiny_template
    sys.modules.pop("tiny_template", None)


def test_racing_processes_fill_one_entry_and_a_third_loads_it(tmp_path):
    """Two processes compiling the same kernel at once both succeed; a later
    process compiles nothing (every signature comes from the cache)."""
    racers = [_child(tmp_path), _child(tmp_path)]
    first = [_result(p) for p in racers]
    assert all(r["misses"] >= 1 for r in first)
    later = _result(_child(tmp_path))
    assert later["hits"] >= 1 and later["misses"] == 0
    assert first[0]["y"] == first[1]["y"] == later["y"]  # same numbers from the cache
    generated = list(tmp_path.glob(f"{kernel_cache.MODULE_PREFIX}*.py"))
    assert len(generated) == 1
    assert not list(tmp_path.glob("*.tmp"))  # no temporary file left behind


def test_the_key_covers_every_bound_source_file(monkeypatch):
    """The slip kernel's key covers the model, the template, the stepper and
    the root finder, and changes when any of them (or a version) changes."""
    from hopsim.models import slip

    bindings = {"VF": slip.vector_field, "EVENT_TIME": slip.event_time}
    text = kernel_cache.render(kernel_template, bindings, cache=True)
    modules = kernel_cache._bound_modules(kernel_template, bindings)
    files = kernel_cache.source_files(modules)
    for name in ("slip", "kernel_template", "dop853", "roots", "system"):
        assert any(m.endswith(f".{name}") for m in files), name
    key = kernel_cache.key_of(text, modules)
    assert kernel_cache.key_of(text, modules) == key

    read = kernel_cache.read_source
    for edited in ("hopsim.hybrid.roots", "hopsim.hybrid.dop853", "hopsim.models.slip"):
        path = files[edited]
        monkeypatch.setattr(
            kernel_cache, "read_source", lambda p, path=path: read(p) + (b"#" if p == path else b"")
        )
        assert kernel_cache.key_of(text, modules) != key, edited
    monkeypatch.setattr(kernel_cache, "read_source", read)
    monkeypatch.setattr(kernel_cache, "versions", lambda: "numba 0.0")
    assert kernel_cache.key_of(text, modules) != key


def test_a_rendered_module_binds_by_import_and_constants():
    """Callables become imports, arrays literals that round-trip exactly."""
    from hopsim.models import slip

    table = np.array([0.1, np.inf, 1 / 3])
    text = kernel_cache.render(
        kernel_template, {"VF": slip.vector_field, "PH_MAX_DURATION": table}, cache=True
    )
    assert "from hopsim.models.slip import vector_field as VF" in text
    assert "CACHE = True" in text
    namespace: dict = {}
    line = next(ln for ln in text.splitlines() if ln.startswith("PH_MAX_DURATION"))
    exec("import numpy as np\ninf = float('inf')\n" + line, namespace)
    assert np.array_equal(namespace["PH_MAX_DURATION"], table)


def test_a_closure_cannot_be_bound(tiny):
    def make():
        from numba import njit

        @njit
        def f(k, y, p):
            return 1.0

        return f

    with pytest.raises(ValueError, match="module-level"):
        kernel_cache.load(tiny, {"F": make(), "SCALE": 2.0})


def test_an_unusable_folder_compiles_in_memory_with_one_warning(tmp_path, monkeypatch, tiny):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    monkeypatch.setenv(kernel_cache.ENV_VAR, str(blocker / "kernels"))  # cannot be created
    with pytest.warns(kernel_cache.KernelCacheWarning, match="compiling kernels in memory"):
        first = kernel_cache.load(tiny, {"F": compiled.no_event_time, "SCALE": 3.0})
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no second warning for the same folder
        second = kernel_cache.load(tiny, {"F": compiled.no_event_time, "SCALE": -1.0})
    y = np.zeros(2)
    assert first.apply(0, y, y) == np.inf and second.apply(0, y, y) == -np.inf
    assert not first.CACHE and not hasattr(first, "__file__")


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root writes anywhere")
def test_a_read_only_folder_compiles_in_memory(tmp_path, monkeypatch, tiny):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o500)
    monkeypatch.setenv(kernel_cache.ENV_VAR, str(folder))
    try:
        with pytest.warns(kernel_cache.KernelCacheWarning):
            module = kernel_cache.load(tiny, {"F": compiled.no_event_time, "SCALE": 5.0})
        assert module.apply(0, np.zeros(1), np.zeros(1)) == np.inf
    finally:
        folder.chmod(0o700)


def test_a_usable_folder_gets_the_module_file(tmp_path, monkeypatch, tiny):
    monkeypatch.setenv(kernel_cache.ENV_VAR, str(tmp_path / "k"))
    module = kernel_cache.load(tiny, {"F": compiled.no_event_time, "SCALE": 7.0})
    path = Path(module.__file__)
    assert path.parent == tmp_path / "k" and path.name.startswith(kernel_cache.MODULE_PREFIX)
    assert module.CACHE and "from hopsim.hybrid.compiled import no_event_time" in path.read_text()
    assert kernel_cache.load(tiny, {"F": compiled.no_event_time, "SCALE": 7.0}) is module


def test_functions_without_a_source_file_compile_in_memory(tmp_path, monkeypatch, tiny):
    """A function defined where no file backs it (a notebook's ``__main__``)
    binds, without a cache file and without a warning."""
    import types

    notebook = types.ModuleType("notebook_cell")
    exec("from numba import njit\n@njit\ndef f(k, y, p):\n    return 2.0 * k\n", vars(notebook))
    monkeypatch.setitem(sys.modules, "notebook_cell", notebook)
    monkeypatch.setenv(kernel_cache.ENV_VAR, str(tmp_path / "k"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        module = kernel_cache.load(tiny, {"F": notebook.f, "SCALE": 0.5})
    assert module.apply(3, np.zeros(1), np.zeros(1)) == 3.0
    assert not hasattr(module, "__file__") and not (tmp_path / "k").exists()
