"""The README's code blocks, as a reader copies them."""

from __future__ import annotations

import re
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]
README = REPO_ROOT / "README.md"
_BLOCK = re.compile(r"^```(\w+)\n(.*?)^```", re.M | re.S)


def blocks(lang: str) -> list[str]:
    """Every fenced block of ``lang`` in the README, in order."""
    text = README.read_text(encoding="utf-8")
    return [body for tag, body in _BLOCK.findall(text) if tag == lang]


def python_block(marker: str) -> str:
    """The one Python block that contains ``marker``."""
    (code,) = [b for b in blocks("python") if marker in b]
    return code


def kinsym_commands() -> list[str]:
    """Every ``.venv/bin/kinsym`` command line of the bash blocks (comments
    dropped), except those addressed to a cluster head node."""
    out = []
    for body in blocks("bash"):
        for line in body.splitlines():
            cmd = line.split("#", 1)[0].strip()
            if cmd.startswith(".venv/bin/kinsym") and "HEAD" not in cmd:
                out.append(cmd)
    return out
