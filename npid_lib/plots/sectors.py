"""Figure 8: the high-gain sectors in the (e, edot) plane (Section 6.1).

:func:`plot_sectors` draws a panel and returns its :class:`SectorArtists`, which hold every
artist (``.artists``) and update the panel in place (``update``), as the sector explorer
dashboard of :mod:`npid_lib.widgets` does. Colours and rcParams come from
:mod:`npid_lib.plots.style` (applied inside ``style_context``, so rcParams are restored);
nothing here calls ``plt.show()``.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..theory import sectors
from ..theory.design import NPIDDesign, SectorLine
from .style import (BACKGROUND_COLOR, BOUNDARY_COLOR, EDGE_COLOR, GUIDE_COLOR, HIGH_GAIN_COLOR, LABEL_COLOR,
                    LOW_GAIN_COLOR, STYLE, TIME_TO_ARRIVE_COLOR, new_axes, style_context)

__all__ = ["BOUNDARY_WIDTH", "LINE_WIDTH", "SectorArtists", "label_state_axes", "plot_sectors"]

#: Line widths: the black sector boundary is drawn wider, underneath the dashed time-to-arrive
#: line, so that both stay visible where they coincide (the slice int e = 0 of Figure 8).
BOUNDARY_WIDTH = 3.0
LINE_WIDTH = 1.5
_REGION_CMAP = ListedColormap([LOW_GAIN_COLOR, HIGH_GAIN_COLOR])


def label_state_axes(ax) -> None:
    """Axis labels of the (e, edot) plane with units."""
    ax.set_xlabel(r"position error $e$ [rad]")
    ax.set_ylabel(r"velocity error $\dot e$ [rad/s]")


def _legend_handles(with_lines: bool = True) -> list:
    """Legend entries of a Figure 8 panel (the time-to-arrive entry only when ``with_lines``)."""
    handles = [
        Patch(facecolor=HIGH_GAIN_COLOR, edgecolor=EDGE_COLOR, label=r"high gain allowed, $x^T Q_{k1} x \geq 0$"),
        Patch(facecolor=LOW_GAIN_COLOR, edgecolor=EDGE_COLOR, label="low gain only"),
        Line2D([], [], color=BOUNDARY_COLOR, lw=BOUNDARY_WIDTH, label="sector boundary in this slice"),
    ]
    if with_lines:
        handles.append(Line2D([], [], color=TIME_TO_ARRIVE_COLOR, lw=LINE_WIDTH, ls="--",
                              label="time-to-arrive line (slice $\\int e = 0$)"))
    return handles


class SectorArtists:
    """The artists of a Figure 8 panel, updatable in place.

    Attributes
    ----------
    ax : matplotlib.axes.Axes
    region : matplotlib.image.AxesImage
        The shaded high-gain region (x' Q_k x >= 0), updated with ``set_data``.
    boundary : matplotlib.contour.QuadContourSet or None
        The zero contour of x' Q_k x in this slice (re-drawn on update; None when the form
        does not change sign in the window).
    lines : list of Line2D
        Two time-to-arrive lines edot = -e / T (hidden when the design has fewer).
    line_labels : list of Text
        'time to arrive T s' next to each line.
    quadrant_labels : list of Text
        I, II, III, IV.
    legend : matplotlib.legend.Legend or None
    """

    def __init__(self, ax, sector_slice: sectors.SectorSlice, lines: Sequence[SectorLine], legend: bool = True):
        self.ax = ax
        e, edot = sector_slice.e, sector_slice.edot
        self.e_range = (float(e[0]), float(e[-1]))
        self.edot_range = (float(edot[0]), float(edot[-1]))
        self.region = ax.imshow(
            sector_slice.mask.astype(float), origin="lower", aspect="auto", cmap=_REGION_CMAP,
            vmin=0.0, vmax=1.0, interpolation="bilinear", extent=(*self.e_range, *self.edot_range),
            zorder=0,
        )
        ax.axhline(0.0, color=GUIDE_COLOR, lw=0.8, zorder=1)
        ax.axvline(0.0, color=GUIDE_COLOR, lw=0.8, zorder=1)
        self.boundary = None
        self.lines = [ax.plot([], [], color=TIME_TO_ARRIVE_COLOR, lw=LINE_WIDTH, ls="--", zorder=3)[0] for _ in range(2)]
        self.line_labels = [
            ax.text(0, 0, "", color=TIME_TO_ARRIVE_COLOR, fontsize=9, ha="left", va="bottom", zorder=4,
                    bbox=dict(boxstyle="round,pad=0.2", fc=BACKGROUND_COLOR, ec="none", alpha=0.8))
            for _ in range(2)
        ]
        pos = {"I": (0.96, 0.95), "II": (0.04, 0.95), "III": (0.04, 0.05), "IV": (0.96, 0.05)}
        self.quadrant_labels = [
            ax.text(x, y, q, transform=ax.transAxes, fontsize=13, fontweight="bold", color=LABEL_COLOR,
                    ha="right" if x > 0.5 else "left", va="top" if y > 0.5 else "bottom", zorder=5)
            for q, (x, y) in pos.items()
        ]
        ax.set_xlim(*self.e_range)
        ax.set_ylim(*self.edot_range)
        label_state_axes(ax)
        self.title = ax.set_title(" ", fontsize=STYLE["axes.titlesize"])
        self.legend = None
        if legend:
            self.legend = ax.legend(handles=_legend_handles(), loc="upper left", bbox_to_anchor=(1.02, 1.0),
                                    borderaxespad=0.0)
        self.update(sector_slice, lines)

    @property
    def artists(self) -> list:
        """Every artist of the panel (the boundary contour only when present)."""
        out = [self.region, self.title, *self.lines, *self.line_labels, *self.quadrant_labels]
        if self.boundary is not None:
            out.append(self.boundary)
        if self.legend is not None:
            out.append(self.legend)
        return out

    def update(self, sector_slice: sectors.SectorSlice, lines: Sequence[SectorLine]) -> None:
        """Show another slice or design in place: new mask, boundary contour and lines.

        The grid must keep the window the panel was made with.
        """
        self.region.set_data(sector_slice.mask.astype(float))
        if self.boundary is not None:
            self.boundary.remove()
            self.boundary = None
        v = sector_slice.value
        if v.min() < 0 < v.max():
            self.boundary = self.ax.contour(
                sector_slice.e, sector_slice.edot, v, levels=[0.0], colors=BOUNDARY_COLOR, linewidths=BOUNDARY_WIDTH, zorder=2
            )
        for i, (artist, label) in enumerate(zip(self.lines, self.line_labels)):
            if i < len(lines):
                le, ld = sectors.line_in_window(lines[i].slope, self.e_range, self.edot_range)
                artist.set_data(le, ld)
                artist.set_visible(True)
                # label near the quadrant II end (e < 0, edot > 0) of the segment
                j = int(np.nanargmin(le)) if np.all(np.isfinite(le)) else 0
                xe, xd = 0.55 * le[j], 0.55 * ld[j]
                label.set_position((xe, xd) if np.isfinite(xe) else (0.0, 0.0))
                label.set_text(f"time to arrive {lines[i].time_to_arrive_s:.3f} s")
                label.set_visible(bool(np.isfinite(xe)))
            else:
                artist.set_data([], [])
                artist.set_visible(False)
                label.set_visible(False)
        self.title.set_text(f"Sectors of high gain: slice $\\int e$ = {sector_slice.int_e:.3g} rad s")


def plot_sectors(
    design: NPIDDesign,
    ax=None,
    int_e: float = 0.0,
    e_range: Sequence[float] = sectors.E_RANGE,
    edot_range: Sequence[float] = sectors.EDOT_RANGE,
    k: int = 0,
    num: int = 301,
    legend: bool = True,
    show_time_to_arrive: bool = True,
) -> SectorArtists:
    """Figure 8: the region of the (e, edot) plane where high gain k is allowed, at fixed int e.

    Shades x' Q_k x >= 0 (Eqn 17), draws the slice's boundary, the time-to-arrive line(s)
    edot = -e / T of the int e = 0 slice (T = 0.324 s for the paper's design) and the
    quadrant labels I-IV.

    Parameters
    ----------
    design : NPIDDesign
        The design whose Q_k is drawn.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure when None.
    int_e : float
        The slice's int e [rad s]; Figure 8 is int e = 0.
    e_range : (float, float)
        Window of e [rad].
    edot_range : (float, float)
        Window of edot [rad/s].
    k : int
        High-gain term index.
    num : int
        Grid points per axis.
    legend : bool
        Draw the legend to the right of the axes.
    show_time_to_arrive : bool
        Draw the time-to-arrive line(s). They are the boundary of the slice int e = 0 only;
        in a slice int e = s the boundary line B'P x = 0 is shifted by -s P13/P11 in edot,
        so pass False there and read the (always drawn) black boundary instead.

    Returns
    -------
    SectorArtists
        Holds every artist made (``.artists``) and can ``update`` in place.
    """
    sl = sectors.sector_slice(design, int_e, e_range, edot_range, num, k)
    with style_context():
        ax = new_axes(ax)
        lines = design.sector_lines(k) if show_time_to_arrive else []
        artists = SectorArtists(ax, sl, lines, legend=legend and show_time_to_arrive)
        if legend and not show_time_to_arrive:
            artists.legend = ax.legend(handles=_legend_handles(with_lines=False), loc="upper left",
                                       bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
        return artists
