"""Plots layer: the suite's style and the plot helpers (matplotlib only; never widgets).

Modules
-------
``style``        the one rcParams style, the palette (role -> colour), :func:`new_axes` and
                 :func:`style_context`; every other module takes its colours from here
``sectors``      Figure 8, the high-gain sectors (:func:`plot_sectors`, :class:`SectorArtists`)
``experiments``  Figures 4-7 and Table 2 of Section 6, simulated
``servo``        the simulated SRV-02B: tracking, stick-slip, signals
``theory``       the theory notebooks' curves (phase rule, Lyapunov function, error norm)
``augmentation`` notebook 05's state panels of ideal-loop runs (integral control)
``live_sweep``   the live sweep's figure (:class:`~npid_lib.plots.live_sweep.LiveSweepArtists`)
``controllers``  the controller comparison and the chatter remedies (notebook 15)

Conventions of every helper
---------------------------
* **Where it draws.** A helper of one panel takes ``ax=None``, a helper of a whole figure
  takes ``fig=None`` (a ``matplotlib.figure.Figure``, which may have no pyplot manager);
  None makes a new pyplot figure of the helper's size (:func:`new_axes`).
* **What it returns.** The list of the artists it drew for the data (Line2D, shaded spans and
  patches, bar containers, collections, annotations), in drawing order; axes decorations
  (labels, titles, legends) stay on the axes and are not in the list, and the axes are
  ``artist.axes`` of any of them. A panel that is updated in place instead returns an
  ``...Artists`` object (:class:`SectorArtists`,
  :class:`~npid_lib.plots.live_sweep.LiveSweepArtists`) holding its axes, ``.artists`` (a
  list of its artists) and ``update(...)``, which shows new data in those same artists.
* **Global state.** No helper calls ``plt.show()``; rcParams are changed only inside
  :func:`style_context`, which restores them (also after an exception).
"""
from .sectors import SectorArtists, label_state_axes, plot_sectors
from .style import (BAND_COLOR, BOUND_COLOR, BOUNDARY_COLOR, CURRENT_COLOR, GUIDE_COLOR, HIGH_GAIN_COLOR, INK,
                    LOW_GAIN_COLOR, M1_COLORS, NO_FRICTION_COLOR, NPID_COLOR, PALETTE, PAPER_COLOR, PID_COLOR,
                    REFERENCE_COLOR, STUCK_COLOR, STYLE, TIME_TO_ARRIVE_COLOR, m1_color, new_axes, new_figure,
                    style_context)
