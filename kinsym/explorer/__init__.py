"""Interactive explorer of the steering four-bar (beyond the paper).

``explore`` is the logic (plain function, testable without a display);
``make_widgets`` wraps it in ipywidgets sliders for JupyterLab.

>>> from kinsym.explorer import explore
>>> s = explore(0.46, -40.0, 31.1918, 40, draw=False)
>>> len(s.roots)
4
"""

from kinsym.explorer.state import ExplorerState, explore
from kinsym.explorer.widgets import DEFAULTS, Explorer, make_widgets

__all__ = ["ExplorerState", "explore", "Explorer", "make_widgets", "DEFAULTS"]
