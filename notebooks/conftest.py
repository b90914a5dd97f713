"""pytest settings for nbval runs over these notebooks.

nbval sends each cell with ``store_history=False``; IPython then cannot see the
cell when it decides whether a trailing ``;`` silences the last value, so a
plot cell ending in ``;`` would show its return value under nbval but not in
Jupyter. Executing with ``store_history=True`` (what Jupyter does) makes the
fresh outputs comparable with the committed ones.
"""

from __future__ import annotations

from nbval.kernel import RunningKernel


def _execute_cell_input(self, cell_input, allow_stdin=None):
    return self.kc.execute(cell_input, store_history=True,
                           allow_stdin=allow_stdin, stop_on_error=False)


RunningKernel.execute_cell_input = _execute_cell_input
