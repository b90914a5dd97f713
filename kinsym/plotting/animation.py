"""A written animation as a notebook output that every renderer shows.

``IPython.display.Image`` of a GIF is stored as ``image/gif``, which
nbconvert's HTML and code hosts render as the text
``<IPython.core.display.Image object>``. :class:`Animation` displays as HTML,
an ``<img>`` with the GIF inline as a data URI, which JupyterLab, nbconvert
and code hosts all render; its plain-text form names the file and the frame
count, and it carries the manifest of its first frame
(:mod:`kinsym.plotting.manifest`), so the notebooks' output check sees what
the animation draws even though the GIF's bytes differ between machines.
"""

from __future__ import annotations

import base64
from dataclasses import dataclass, field
from pathlib import Path

from kinsym.plotting.manifest import MIME

__all__ = ["Animation"]


@dataclass
class Animation:
    """A GIF on disk (``path``), its frame count and its first frame's
    manifest."""

    path: Path
    manifest: dict = field(default_factory=dict, repr=False)
    frames: int = 0

    def __post_init__(self) -> None:
        self.path = Path(self.path)

    def html(self, alt: str | None = None) -> str:
        """``<img src="data:image/gif;base64,...">``."""
        data = base64.b64encode(self.path.read_bytes()).decode("ascii")
        alt = alt or f"animation: {self.path.stem.replace('_', ' ')}"
        return f'<img src="data:image/gif;base64,{data}" alt="{alt}"/>'

    def __str__(self) -> str:
        return f"animation {self.path.name}, {self.frames} frames"

    def _repr_mimebundle_(self, include=None, exclude=None):
        bundle = {"text/html": self.html(), "text/plain": str(self)}
        if self.manifest:
            bundle[MIME] = self.manifest
        return bundle
