"""The project speaks for itself: no source, test, notebook or doc refers to
tracker numbers, commit hashes or the way the work was organised."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FILES = sorted(
    p for pattern in ("kinsym/**/*.py", "tests/*.py", "benchmarks/*.py",
                      "scripts/*.py", "notebooks/*.ipynb", "*.md", "Makefile")
    for p in ROOT.glob(pattern))
HASH = r"(?=[0-9a-f]*[a-f])(?=[0-9a-f]*\d)[0-9a-f]{7,40}"  # letters and digits
# split so that this file does not match itself
WORDS = re.compile(
    r"\bissues?\s*#?\d|\biss" + r"ue\b|\baccept" + r"ance\b"
    + rf"|\bfixed in {HASH}|\(\s*{HASH}\s*\)|\bsince {HASH}\b|\bdesign card\b",
    re.IGNORECASE)


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_process_words(path):
    text = path.read_text(encoding="utf-8")
    hits = [m.group(0) for m in WORDS.finditer(text)]
    assert not hits, hits


def test_the_check_sees_files():
    assert len(FILES) > 50
    assert ROOT / "kinsym" / "report" / "build.py" in FILES


@pytest.mark.parametrize("text", [
    "see iss" + "ue 12", "the iss" + "ue's fix", "as the iss" + "ue says",
    "fixed in 1a2b3c" + "4d", "the accept" + "ance example", "(deadbe" + "e1)"])
def test_the_check_can_fail(text):
    assert WORDS.search(text)
