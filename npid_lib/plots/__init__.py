"""Plots layer: the suite's style and the plot helpers (matplotlib; never widgets)."""
from .sectors import STYLE, SectorArtists, label_state_axes, new_axes, plot_sectors, style_context
