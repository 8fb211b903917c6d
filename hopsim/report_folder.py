"""Report folders are all or nothing.

:func:`staged` checks the requested folder before anything is computed, lets
the writers fill a temporary folder beside it and renames that into place only
when the report is complete, so a failed or interrupted run never leaves a
partial folder under the requested name. An earlier report there is replaced
whole; a folder that holds anything else is never touched.
"""

from __future__ import annotations

import contextlib
import os
import shutil
from collections.abc import Iterator
from pathlib import Path

from .params import ParameterError

MARK = "summary.json"  # every report folder has one: what may be replaced


def check_out(out: Path) -> None:
    """Refuse, with what to change, a folder that cannot become a report:
    a file, a path under a file, an unwritable place, a foreign folder."""
    if out.exists() and not out.is_dir():
        raise ParameterError(f"--out {out} is a file; give a folder for the report")
    if out.is_dir() and any(out.iterdir()) and not (out / MARK).is_file():
        raise ParameterError(
            f"--out {out} holds files but no report ({MARK}); give a new or empty folder"
        )
    base = out.parent
    while not base.exists():
        base = base.parent
    if not base.is_dir():
        raise ParameterError(f"--out {out} lies under the file {base}; give a folder elsewhere")
    if not os.access(base, os.W_OK | os.X_OK):
        raise ParameterError(f"--out {out}: cannot write into {base}; give a writable folder")


@contextlib.contextmanager
def staged(out: Path) -> Iterator[Path]:
    """A temporary folder beside ``out`` to write the report into; renamed to
    ``out`` when the block ends normally, removed when it raises (Ctrl-C too)."""
    check_out(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.partial-{os.getpid()}")
    shutil.rmtree(tmp, ignore_errors=True)  # left by a killed run of this pid
    tmp.mkdir()
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    old = out.with_name(f".{out.name}.old-{os.getpid()}")
    if out.exists():
        out.rename(old)
    tmp.rename(out)
    shutil.rmtree(old, ignore_errors=True)
