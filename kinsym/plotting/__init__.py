"""Plot helpers in one house style: ``plot_<what>(..., ax=None) -> (fig, ax)``."""

from kinsym.plotting.style import COLORS, finish, house_style, new_axes, save

__all__ = ["COLORS", "finish", "house_style", "new_axes", "save"]
