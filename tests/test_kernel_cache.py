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

from hopsim import simulate
from hopsim.hybrid import compiled, kernel_cache, kernel_template
from hopsim.models import MODELS

# A model module of its own (so that a test can edit it): a ball falling from
# 1 m onto the ground, with gravity G.
BALL = """
from numba import njit
from hopsim.hybrid.system import Guard, HybridSystem, Phase

G = 9.81


@njit
def vector_field(mode, t, y, p, dy):
    dy[0] = y[1]
    dy[1] = -G


@njit
def guard(k, t, y, p):
    return y[0]


@njit
def reset(k, t, y, p, out):
    out[0] = 0.0
    out[1] = -0.5 * y[1]


SYSTEM = HybridSystem(
    name="ball", state_names=("z", "v"), phases=(Phase("air"),),
    guards=(Guard("impact", "air", -1, "air"),),
    vector_field=vector_field, guard=guard, reset=reset,
)
"""

# A new process: the ball's first-return map to its impact, and the cache
# statistics of the kernel and the map.
CHILD = """
import json, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
from ball_model import SYSTEM
from hopsim.hybrid.compiled import build_kernel, build_section_map
section_map = build_section_map(SYSTEM, "impact")
status, t, _, y = section_map(np.array([1.0, 0.0]), 0, np.zeros(1), 10.0, 1e-10, 1e-12)
stats = [f.stats for f in (build_kernel(SYSTEM), section_map.compiled)]
print(json.dumps({
    "hits": sum(sum(s.cache_hits.values()) for s in stats),
    "misses": sum(sum(s.cache_misses.values()) for s in stats),
    "t": t,
    "y": y.tolist(),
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


def _child(folder: Path, model_dir: Path) -> subprocess.Popen:
    env = {**os.environ, kernel_cache.ENV_VAR: str(folder)}
    return subprocess.Popen(
        [sys.executable, "-c", CHILD, str(model_dir)],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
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


def test_kernels_compile_once_per_machine(tmp_path):
    """Two processes compiling the same kernel at once both succeed; a later
    process compiles nothing (every signature comes from the cache)."""
    cache, model_dir = tmp_path / "cache", tmp_path / "model"
    model_dir.mkdir()
    (model_dir / "ball_model.py").write_text(BALL)
    racers = [_child(cache, model_dir), _child(cache, model_dir)]
    first = [_result(p) for p in racers]
    assert all(r["misses"] >= 1 for r in first)
    later = _result(_child(cache, model_dir))
    assert later["hits"] >= 1 and later["misses"] == 0
    assert all((r["t"], r["y"]) == (later["t"], later["y"]) for r in first)  # same numbers
    assert abs(later["t"] - (2.0 / 9.81) ** 0.5) < 1e-12
    assert len(list(cache.glob(f"{kernel_cache.MODULE_PREFIX}*.py"))) == 2  # kernel, map
    assert not list(cache.glob(".*.tmp"))  # no temporary file left behind


def test_editing_a_model_file_gives_new_kernels(tmp_path, monkeypatch):
    """The key follows the model's source file (numba alone would not notice
    an edit of a callee in another file)."""
    (tmp_path / "ball_model.py").write_text(BALL)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "ball_model", raising=False)
    import ball_model

    bindings = {"VF": ball_model.vector_field, "GUARD": ball_model.guard}
    text = kernel_cache.render(kernel_template, bindings, cache=True)
    modules = kernel_cache._bound_modules(kernel_template, bindings)
    assert "ball_model" in kernel_cache.source_files(modules)
    key = kernel_cache.key_of(text, modules)
    (tmp_path / "ball_model.py").write_text(BALL.replace("G = 9.81", "G = 9.0"))
    assert kernel_cache.key_of(text, modules) != key
    sys.modules.pop("ball_model")


def test_the_key_covers_every_bound_source_file(monkeypatch):
    """The slip kernel's key covers the model, the template, the stepper and
    the root finder, and changes when any of them (or a version) changes."""
    from hopsim.models.slip import equations as slip

    bindings = {"VF": slip.vector_field, "EVENT_TIME": slip.event_time}
    text = kernel_cache.render(kernel_template, bindings, cache=True)
    modules = kernel_cache._bound_modules(kernel_template, bindings)
    files = kernel_cache.source_files(modules)
    for name in ("equations", "kernel_template", "dop853", "roots", "system"):
        assert any(m.endswith(f".{name}") for m in files), name
    key = kernel_cache.key_of(text, modules)
    assert kernel_cache.key_of(text, modules) == key

    read = kernel_cache.read_source
    for edited in ("hopsim.hybrid.roots", "hopsim.hybrid.dop853", "hopsim.models.slip.equations"):
        path = files[edited]
        monkeypatch.setattr(
            kernel_cache, "read_source", lambda p, path=path: read(p) + (b"#" if p == path else b"")
        )
        assert kernel_cache.key_of(text, modules) != key, edited
    monkeypatch.setattr(kernel_cache, "read_source", read)
    monkeypatch.setattr(kernel_cache, "versions", lambda: "numba 0.0")
    assert kernel_cache.key_of(text, modules) != key


def test_a_kernel_compiles_one_specialisation_of_the_reset(tmp_path, monkeypatch):
    """The event loop's guard index is an int64 from its start (not the
    literal −1), so numba compiles the model's reset and update once, not
    also for a Literal[int](−1) (a second compile of, e.g., Thumper's
    impact maps and the HZD controller's updates)."""
    (tmp_path / "ball_model.py").write_text(BALL)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "ball_model", raising=False)
    monkeypatch.setenv(kernel_cache.ENV_VAR, str(tmp_path / "cache"))  # compiled here
    import ball_model

    section_map = compiled.build_section_map(ball_model.SYSTEM, "impact")
    status, t, _, _ = section_map(np.array([1.0, 0.0]), 0, np.zeros(1), 10.0, 1e-10, 1e-12)
    assert status == 0 and abs(t - (2.0 / 9.81) ** 0.5) < 1e-9
    assert [str(s[0]) for s in ball_model.reset.signatures] == ["int64"]
    sys.modules.pop("ball_model")


def test_a_section_map_runs_the_kernel_compiled_for_simulate():
    """The section map calls the system's kernel with the argument types a
    run from Python gives it (int64, not integer literals), so it links the
    kernel already compiled instead of compiling a second one (~15 s a
    system cold). Checked on the SLIP's section map compiled here, in memory."""
    from hopsim.hybrid import section_template

    m = MODELS["slip"]()
    system, y0 = m.system, m.state(xd_c=3.0, z_c=0.26)
    kernel = compiled.build_kernel(system)
    simulate(m, y0, t_end=0.1)
    bindings = {"KERNEL": kernel, "CAP": 4 * len(system.guards) + 64, "N": system.n,
                "N_Z": system.n_discrete}  # fmt: skip
    text = kernel_cache.render(section_template, bindings, cache=False)
    module = kernel_cache._exec_in_memory("section_map_under_test", text)
    apex = compiled.build_section_map(system, "apex")
    args = (np.asarray(y0, float), 0, m.pack(), 5.0, 1e-10, 1e-12)
    here = module.section_map(*args, apex.stop, apex.enabled)
    assert len(kernel.signatures) == 1, [str(s) for s in kernel.signatures]
    assert here[0] == 0 and here[1] > 0.0
    assert [np.asarray(v).tolist() for v in here] == [np.asarray(v).tolist() for v in apex(*args)]
    sys.modules.pop("section_map_under_test")


def test_a_rendered_module_binds_by_import_and_constants():
    """Callables become imports, arrays literals that round-trip exactly."""
    from hopsim.models.slip import equations as slip

    table = np.array([0.1, np.inf, 1 / 3])
    text = kernel_cache.render(
        kernel_template, {"VF": slip.vector_field, "PH_MAX_DURATION": table}, cache=True
    )
    assert "from hopsim.models.slip.equations import vector_field as VF" in text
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


def test_a_read_only_folder_compiles_in_memory(tmp_path, monkeypatch, tiny):
    """A folder that exists but takes no files (a read-only file system:
    creating a file there fails with EROFS, for root too; simulated, as file
    permissions do not stop root) gives one warning and a module compiled in
    memory, and nothing is written there."""
    import errno
    import tempfile

    folder = tmp_path / "ro"
    folder.mkdir()
    mkstemp = tempfile.mkstemp

    def read_only(*args, dir=None, **kwargs):
        if dir is not None and Path(dir) == folder:
            raise OSError(errno.EROFS, os.strerror(errno.EROFS), str(folder))
        return mkstemp(*args, dir=dir, **kwargs)

    monkeypatch.setattr(tempfile, "mkstemp", read_only)
    monkeypatch.setenv(kernel_cache.ENV_VAR, str(folder))
    with pytest.warns(kernel_cache.KernelCacheWarning, match="Read-only file system"):
        module = kernel_cache.load(tiny, {"F": compiled.no_event_time, "SCALE": 5.0})
    assert module.apply(0, np.zeros(1), np.zeros(1)) == np.inf
    assert not module.CACHE and not hasattr(module, "__file__")
    assert not list(folder.iterdir())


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


def test_the_key_follows_user_modules_but_not_installed_packages(tmp_path, monkeypatch):
    """A user model's own helper module is keyed; numpy and numba are keyed by
    their versions, not their files."""
    (tmp_path / "user_helpers.py").write_text("def h():\n    return 2.0\n")
    (tmp_path / "user_model.py").write_text("import numpy as np\nfrom user_helpers import h\n")
    (tmp_path / "user_main.py").write_text("import user_model\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    for name in ("user_helpers", "user_model", "user_main"):
        monkeypatch.delitem(sys.modules, name, raising=False)
    import user_main  # noqa: F401

    files = kernel_cache.source_files({"user_main"})
    assert {"user_main", "user_model", "user_helpers"} <= set(files)
    assert not any(name.startswith(("numpy", "numba")) for name in files)
    for name in ("user_helpers", "user_model", "user_main"):
        sys.modules.pop(name)


def test_prune_removes_the_kernels_no_longer_produced(tmp_path, monkeypatch, tiny, capsys):
    """Each kernel's header records its sources: after an edit of one of them
    its kernels are stale and ``prune`` removes them with numba's files, while
    the others stay (and a file of an older hopsim, without a record, goes)."""
    from hopsim.cli import main

    folder = tmp_path / "k"
    monkeypatch.setenv(kernel_cache.ENV_VAR, str(folder))
    for name, scale in (("user_a", 2.0), ("user_b", 3.0)):
        (tmp_path / f"{name}.py").write_text(
            f"from numba import njit\n\n\n@njit\ndef f(k, y, p):\n    return {scale} * k\n"
        )
    import user_a
    import user_b

    try:
        a = kernel_cache.load(tiny, {"F": user_a.f, "SCALE": 1.0})
        b = kernel_cache.load(tiny, {"F": user_b.f, "SCALE": 1.0})
        assert a.apply(1, np.zeros(1), np.zeros(1)) == 2.0  # numba writes its cache files
        assert b.apply(1, np.zeros(1), np.zeros(1)) == 3.0
        old = folder / f"{kernel_cache.MODULE_PREFIX}{'0' * 32}.py"
        old.write_text(f"# hopsim kernel {'0' * 64}\n'''written before records'''\n")
        states = {e.name: e.state for e in kernel_cache.entries(folder)}
        assert states == {
            a.__name__: kernel_cache.CURRENT,
            b.__name__: kernel_cache.CURRENT,
            old.stem: kernel_cache.STALE,
        }
        a_files = next(e.files for e in kernel_cache.entries(folder) if e.name == a.__name__)
        assert any(f.suffix == ".nbc" for f in a_files)  # numba's compiled code counts in

        (tmp_path / "user_a.py").write_text((tmp_path / "user_a.py").read_text() + "# edited\n")
        by_name = {e.name: e for e in kernel_cache.entries(folder)}
        assert by_name[a.__name__].state == kernel_cache.STALE
        assert by_name[a.__name__].reason == "user_a changed"
        assert by_name[b.__name__].state == kernel_cache.CURRENT

        assert main(["cache", "prune"]) == 0
        assert "removed 2 stale kernels" in capsys.readouterr().out
        assert not any(f.exists() for f in a_files) and not old.exists()
        assert [e.name for e in kernel_cache.entries(folder)] == [b.__name__]
        assert Path(b.__file__).exists()

        assert main(["cache", "info"]) == 0
        assert "current      1 kernels" in capsys.readouterr().out
        assert main(["cache", "prune", "--all"]) == 0
        assert kernel_cache.entries(folder) == [] and not list(folder.glob("__pycache__/*"))
    finally:
        for name in ("user_a", "user_b"):
            sys.modules.pop(name, None)


@pytest.mark.parametrize("name", sorted(MODELS))
def test_every_model_kernel_can_be_saved(name):
    """numba writes no kernel to disk that holds a run-time pointer (a
    "dynamic global", e.g. a dispatcher passed as a value into a function
    that is not inlined): it would compile again in every process, with only
    a NumbaWarning to say so. Every registered model's event loop must be
    free of them."""
    model = MODELS[name]()
    simulate(model, model.state(), t_end=0.05)
    kernel = compiled.build_kernel(model.system)
    assert kernel.overloads
    for sig, cres in kernel.overloads.items():
        assert not cres.library.has_dynamic_globals, f"{name}: kernel {sig} cannot be cached"
