"""Progress on stderr for long commands (tqdm).

Shown only when stderr is a terminal and not ``quiet``; a pipe, a file or a
test's captured stderr stays silent.
"""

from __future__ import annotations

import sys

__all__ = ["Progress", "progress_enabled"]


def progress_enabled(quiet: bool = False, stream=None) -> bool:
    """True when progress should be drawn: not quiet and ``stream`` (default
    stderr) is a terminal."""
    stream = sys.stderr if stream is None else stream
    isatty = getattr(stream, "isatty", None)
    return not quiet and bool(isatty and isatty())


class Progress:
    """A tqdm bar of ``total`` steps on stderr, or nothing when disabled.

    ``step(label)`` finishes the previous step and names the next one;
    ``update(k)`` advances by k (chunks of a batch). Use as a context manager.
    """

    def __init__(self, total: int, desc: str, *, quiet: bool = False,
                 unit: str = "step", stream=None):
        self.enabled = progress_enabled(quiet, stream)
        self._bar = None
        self._started = False
        if self.enabled:
            from tqdm import tqdm

            self._bar = tqdm(total=total, desc=desc, unit=unit, leave=False,
                             file=sys.stderr if stream is None else stream,
                             dynamic_ncols=True)

    def step(self, label: str) -> None:
        if self._bar is None:
            return
        if self._started:
            self._bar.update(1)
        self._started = True
        self._bar.set_postfix_str(label, refresh=True)

    def update(self, k: int = 1) -> None:
        if self._bar is not None:
            self._bar.update(k)

    def close(self) -> None:
        if self._bar is not None:
            if self._started and self._bar.n < self._bar.total:
                self._bar.update(self._bar.total - self._bar.n)
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
