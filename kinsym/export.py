"""Output folders written all or nothing.

Every export (``kinsym design --out DIR``, ``kinsym chart --out DIR``) goes
through :func:`atomic_folder`: the files are written into a temporary folder
beside the target (same parent, so the same file system) and moved into the
target by renames only once every file is complete. A failure while writing
(a full disk, a file-size limit, a figure that cannot be drawn) removes the
temporary folder and leaves the target exactly as it was; other files in the
target folder are never touched.

:func:`check_out_dir` is the cheap check run before any computation: an
empty path, an existing file, or a place where no folder can be created
is refused at once, not after the work.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from kinsym.errors import InputError, OutputWriteError

__all__ = ["check_out_dir", "atomic_folder", "atomic_write_text"]

_ALLOWED = "a folder path (existing or to be created) in a writable place"


def _nearest_existing(path: Path) -> Path:
    p = path
    while not os.path.lexists(p):
        if p.parent == p:
            break
        p = p.parent
    return p


def check_out_dir(name: str, value) -> Path:
    """``value`` as a folder that can be written, or InputError naming
    ``name`` (e.g. ``--out``): one line, before any computation."""
    if value is None or not str(value).strip():
        raise InputError(f"{name}={str(value or '')!r} is empty; allowed: "
                         f"{_ALLOWED}")
    out = Path(os.path.expanduser(str(value)))
    if os.path.lexists(out) and not out.is_dir():
        raise InputError(f"{name}={str(value)!r} is an existing file, not a "
                         f"folder; allowed: {_ALLOWED}")
    # the temporary folder is created beside the target, so its parent (or
    # the nearest ancestor that exists) must take new entries
    base = _nearest_existing(out.absolute().parent)
    if not base.is_dir():
        raise InputError(f"{name}={str(value)!r}: {str(base)!r} is not a folder; "
                         f"allowed: {_ALLOWED}")
    # a real probe, not os.access (which says yes to root on a read-only
    # mount or /proc): make and remove an empty folder where the temporary
    # one will go
    for place in ([out] if out.is_dir() else []) + [base]:
        try:
            os.rmdir(tempfile.mkdtemp(prefix=".kinsym-probe-", dir=place))
        except OSError as exc:
            raise InputError(f"{name}={str(value)!r}: cannot create a folder in "
                             f"{str(place)!r} ({exc.strerror or exc}); allowed: "
                             f"{_ALLOWED}") from None
    return out


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _reason(exc: BaseException) -> str:
    if isinstance(exc, OSError):
        text = exc.strerror or str(exc) or type(exc).__name__
        # the file by its name: its temporary folder is gone by now
        return f"{text} ({Path(str(exc.filename)).name})" if exc.filename else text
    return f"{type(exc).__name__}: {' '.join(str(exc).split())[:200]}"


@contextmanager
def atomic_folder(target: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary folder beside ``target``; on a clean exit move each
    file written there into ``target`` (created if needed) by a rename.

    Raises OutputWriteError (one line; the CLI exits 1) when the folder cannot
    be created or a write fails; ``target`` is then as it was.
    """
    shown = Path(target)
    # beside the real folder (a symlinked target included), so that every
    # rename stays on one file system
    out = Path(os.path.realpath(shown))
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.partial-",
                                    dir=out.parent))
        os.chmod(tmp, 0o777 & ~_umask())  # a new folder as mkdir would make it
    except OSError as exc:
        raise OutputWriteError(f"cannot write {str(shown)!r}: {_reason(exc)}; "
                               "nothing was written") from None
    try:
        try:
            yield tmp
        except (OSError, MemoryError) as exc:
            raise OutputWriteError(
                f"cannot write {str(shown)!r}: {_reason(exc)}; nothing was "
                "written, the folder is as it was") from None
        try:
            if not os.path.lexists(out):
                os.rename(tmp, out)  # the whole folder in one step
                return
            for f in sorted(tmp.iterdir()):
                os.replace(f, out / f.name)
        except OSError as exc:
            raise OutputWriteError(f"cannot move the files into {str(shown)!r}: "
                                   f"{_reason(exc)}") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def atomic_write_text(target: str | os.PathLike, text: str, *,
                      what: str = "the file") -> Path:
    """Write ``text`` (UTF-8) to the file ``target`` all or nothing: a
    temporary file beside it, renamed in when complete. Raises
    OutputWriteError naming ``what`` (the CLI exits 1); ``target`` is then as
    it was."""
    out = Path(target)
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", dir=out.parent)
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.chmod(tmp, 0o666 & ~_umask())  # a new file as open() would make it
        os.replace(tmp, out)
    except (OSError, MemoryError) as exc:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)
        raise OutputWriteError(f"cannot write {what} {str(out)!r}: "
                               f"{_reason(exc)}") from None
    return out
