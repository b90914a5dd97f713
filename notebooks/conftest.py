"""pytest settings for nbval runs over these notebooks.

1. nbval sends each cell with ``store_history=False``; IPython then cannot see
   the cell when it decides whether a trailing ``;`` silences the last value,
   so a plot cell ending in ``;`` would show its return value under nbval but
   not in Jupyter. Executing with ``store_history=True`` (what Jupyter does)
   makes the fresh outputs comparable with the committed ones.

2. How a committed output is compared with a fresh one (after the patterns of
   nbval_sanitize.cfg):

   - text (stdout, text/plain, text/html, ...): with :func:`kinsym.fmt.agree`,
     i.e. exactly, except that a decimal number may differ by one unit in its
     last printed place (same places, same width). That is the resolution of
     the printed text: a value on a rounding boundary prints either way on two
     CPUs whose sin/cos differ by an ulp. Integers, words, signs and layout are
     compared exactly.
   - a figure's manifest (output type ``kinsym.plotting.manifest.MIME``:
     titles, labels, legends, quantised data): with
     :func:`kinsym.plotting.manifest.manifest_problems`, so a committed picture
     whose labels or data differ from what the code draws now fails, although
     nbval never compares PNG bytes.
"""

from __future__ import annotations

from nbval.kernel import RunningKernel
from nbval.plugin import IPyNbCell

from kinsym.fmt import agree, disagreements
from kinsym.plotting.manifest import KIND, manifest_problems


def _execute_cell_input(self, cell_input, allow_stdin=None):
    return self.kc.execute(cell_input, store_history=True,
                           allow_stdin=allow_stdin, stop_on_error=False)


RunningKernel.execute_cell_input = _execute_cell_input


class Printed(str):
    """An output text that equals another when :func:`kinsym.fmt.agree` says so."""

    def __eq__(self, other):
        return isinstance(other, str) and agree(str(self), str(other))

    def __ne__(self, other):
        return not self == other

    __hash__ = str.__hash__


class Manifest(dict):
    """A figure manifest that equals another when no problem is found."""

    def __eq__(self, other):
        return isinstance(other, dict) and not manifest_problems(dict(self),
                                                                 dict(other))

    def __ne__(self, other):
        return not self == other

    __hash__ = None


_sanitize = IPyNbCell.sanitize


def _compared(self, s):
    s = _sanitize(self, s)
    if isinstance(s, str):
        return Printed(s)
    if isinstance(s, dict) and s.get("kind") == KIND:
        return Manifest(s)
    return s


IPyNbCell.sanitize = _compared


_format = IPyNbCell.format_output_compare


def _explained(self, key, left, right):
    """A differing manifest is reported as its differences, not as two dicts;
    a differing text also says why it does not agree."""
    if isinstance(left, Manifest):
        self.comparison_traceback.append(
            f" mismatch '{key}' (the figure no longer matches what the code "
            "draws):\n  " + "\n  ".join(manifest_problems(dict(left),
                                                         dict(right))[:20]))
        return
    _format(self, key, left, right)
    if isinstance(left, Printed) and isinstance(right, str):
        self.comparison_traceback.append(
            "  beyond the tolerance: " + "; ".join(disagreements(left, right)[:5]))


IPyNbCell.format_output_compare = _explained
