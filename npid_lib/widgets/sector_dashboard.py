"""The sector explorer (notebook 13): Figure 8 live, for chosen Q_L, K1 and int e slice.

:func:`sector_explorer` builds a :class:`SectorExplorer`: sliders for Q_L = diag(q_edot, q_e,
q_int e), the high-gain direction K1 and the slice int e, the Figure 8 panel
(:class:`~npid_lib.plots.sectors.SectorArtists`, updated in place) and a readout of the time
to arrive, Proposition 3's CPB test, the rest axis and the fraction of state space where high
gain is allowed. The readout's colour key uses the palette of :mod:`npid_lib.plots.style`.
"""
from __future__ import annotations

from typing import Sequence

import ipywidgets as widgets
import numpy as np

from ..plots.sectors import SectorArtists
from ..plots.style import HIGH_GAIN_COLOR, TIME_TO_ARRIVE_COLOR, style_context
from ..theory import sector_fraction, sectors
from ..theory.design import NPIDDesign, paper_design
from .base import Dashboard, slider


class SectorExplorer(Dashboard):
    """Figure 8 live: the high-gain sector in the (e, edot) plane for chosen Q_L, K1 and int e.

    Built by :func:`sector_explorer`. The plant A, B, C and the low-gain K0 come from the
    base design; Q_L = diag(q_edot, q_e, q_int e) and K1 come from the controls.
    """

    def __init__(self, design: NPIDDesign, e_range, edot_range, num: int, n_samples: int, seed: int):
        if design.n != 3:
            raise ValueError(f"design: the sector explorer needs three states (edot, e, int e), got n = {design.n}")
        self.base = design
        self.e_range, self.edot_range, self.num = e_range, edot_range, num
        self.n_samples, self.seed = n_samples, seed
        v, p = design.velocity_index, design.position_index
        i = sectors.other_index(design)
        self.order = (v, p, i)
        ql = np.diag(design.Q_L)
        k1 = design.K_high[0].ravel()
        log = dict(base=10, min=-3, max=3, step=0.05, readout_format=".3g")
        controls = {
            "q_edot": slider(widgets.FloatLogSlider, "Q_L edot", ql[v], "Q_L weight on edot", **log),
            "q_e": slider(widgets.FloatLogSlider, "Q_L e", ql[p], "Q_L weight on e", **log),
            "q_int": slider(widgets.FloatLogSlider, "Q_L int e", ql[i], "Q_L weight on int e", **log),
            "k1_edot": slider(widgets.FloatSlider, "K1 edot [V s/rad]", k1[v], "K1 velocity component",
                              min=-10.0, max=10.0, step=0.05),
            "k1_e": slider(widgets.FloatSlider, "K1 e [V/rad]", k1[p], "K1 position component",
                           min=-100.0, max=100.0, step=0.01),
            "k1_int": slider(widgets.FloatSlider, "K1 int e [V/(rad s)]", k1[i], "K1 integral component",
                             min=-300.0, max=300.0, step=1.0),
            "int_e": slider(widgets.FloatSlider, "slice int e [rad s]", 0.0, "int e of the slice",
                            min=-20.0, max=20.0, step=0.5),
        }
        super().__init__(controls, "Sectors on which high gain is enabled (Figure 8, Section 6.1)", figsize=(6.4, 4.4))
        self._design_key = None
        self._design: NPIDDesign | None = None
        self._fractions: tuple = ()
        self.ax = self.figure.add_subplot(1, 1, 1)
        with style_context():
            sl = sectors.sector_slice(design, 0.0, e_range, edot_range, num)
            # no matplotlib legend here (it costs a third of each redraw): the key is HTML
            self.panel = SectorArtists(self.ax, sl, design.sector_lines(0), legend=False)
            self.figure.subplots_adjust(left=0.13, right=0.97, bottom=0.12, top=0.92)
        self.refresh()

    def design_for(self, values: dict) -> NPIDDesign:
        """The NPIDDesign for the controls' Q_L and K1 (raises ValueError when invalid)."""
        v, p, i = self.order
        ql = np.zeros(3)
        ql[[v, p, i]] = [values["q_edot"], values["q_e"], values["q_int"]]
        k1 = np.zeros(3)
        k1[[v, p, i]] = [values["k1_edot"], values["k1_e"], values["k1_int"]]
        if not np.any(k1):
            raise ValueError("K1: expected a nonzero high-gain direction, got K1 = [0, 0, 0] (no high-gain term)")
        key = (tuple(ql), tuple(k1))
        if key != self._design_key:
            b = self.base
            d = NPIDDesign(b.A, b.B, b.C, b.K0, [k1], np.diag(ql), b.velocity_index, b.position_index)
            self._design, self._design_key = d, key
            self._fractions = (
                sector_fraction.fraction_exact(d),
                sector_fraction.fraction_monte_carlo(d, n_samples=self.n_samples, seed=self.seed),
            )
        return self._design

    def render(self, values: dict) -> None:
        d = self.design_for(values)
        sl = sectors.sector_slice(d, values["int_e"], self.e_range, self.edot_range, self.num)
        lines = d.sector_lines(0)
        with style_context():
            self.panel.update(sl, lines)
        self.set_readout(self.readout_lines(d, sl, lines))

    def readout_lines(self, d: NPIDDesign, sl: sectors.SectorSlice, lines) -> list[str]:
        """The readout's HTML lines: K1, time to arrive, CPB test, rest axis, fractions."""
        v, p, i = self.order
        k1 = d.K_high[0].ravel()
        exact, mc = self._fractions
        tta = ", ".join(f"{ln.time_to_arrive_s:.4f} s" for ln in lines) or "none (no boundary line in II/IV)"
        cpb = d.cpb
        holds = "holds" if cpb > 0 else "does NOT hold"
        rest = sectors.rest_axis_in_sector(d)
        return [
            f"Q_L = diag({d.Q_L[v, v]:.3g}, {d.Q_L[p, p]:.3g}, {d.Q_L[i, i]:.3g}); "
            f"K1 = [{k1[v]:.4g}, {k1[p]:.4g}, {k1[i]:.4g}] (edot, e, int e)",
            f"slice int e = {sl.int_e:.3g} rad s; time to arrive (int e = 0): {tta}",
            f"CPB = {cpb:.4f}: Proposition 3 (Eqn 31) {holds} (friction compensation for K1 along C)",
            f"rest axis edot = 0, e != 0 in the sector for this K1: {'yes' if rest else 'no'} "
            f"(Q_k1[e,e] = {d.Q_k[0][p, p]:.4f})",
            f"fraction of state space with high gain allowed: {exact.value:.4f} exact (1 - angle(PB, K1')/pi); "
            f"Monte Carlo {mc.value:.4f} +- {mc.stderr:.4f} (N = {mc.n_points}, seed {self.seed}); "
            "directions uniform in (edot [rad/s], e [rad], int e [rad s])",
            f"share of this window allowed: {100 * sl.window_fraction:.1f} %",
            f"<span style='background:{HIGH_GAIN_COLOR}'>&nbsp;shaded&nbsp;</span>: high gain allowed "
            "(x' Q_k1 x >= 0); black: sector boundary in this slice; "
            f"<span style='color:{TIME_TO_ARRIVE_COLOR}'>red dashed</span>: time-to-arrive line of the slice int e = 0",
        ]


def sector_explorer(
    design: NPIDDesign | None = None,
    e_range: Sequence[float] = sectors.E_RANGE,
    edot_range: Sequence[float] = sectors.EDOT_RANGE,
    num: int = 201,
    n_samples: int = 20_000,
    seed: int = sector_fraction.MC_SEED,
) -> SectorExplorer:
    """The sector explorer dashboard: Q_L, K1 and the int e slice against Figure 8.

    Parameters
    ----------
    design : NPIDDesign, optional
        Base design (plant, K0, default Q_L and K1); the paper's Section 6 design by default.
    e_range : (float, float)
        Window of e [rad].
    edot_range : (float, float)
        Window of edot [rad/s].
    num : int
        Grid points per axis of the slice.
    n_samples : int
        Monte Carlo unit vectors for the fraction of state space.
    seed : int
        Monte Carlo seed.

    Returns
    -------
    SectorExplorer
        An ipywidgets VBox; display it (last expression of a cell).
    """
    if design is None:
        design = paper_design()
    return SectorExplorer(design, tuple(e_range), tuple(edot_range), num, n_samples, seed)
