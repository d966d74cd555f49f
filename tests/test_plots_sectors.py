"""npid_lib.plots.sectors: plot_sectors (Figure 8) returns its artists, keeps rcParams, honours ax."""
from __future__ import annotations

import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib as mpl  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.image import AxesImage  # noqa: E402

from npid_lib.plots import sectors as plots  # noqa: E402
from npid_lib.plots import style  # noqa: E402
from npid_lib.theory import sectors  # noqa: E402
from npid_lib.paper import srv02b  # noqa: E402
from npid_lib.theory.design import NPIDDesign  # noqa: E402


from plots_helpers import close_figures, design, rc_snapshot  # noqa: E402,F401 (fixtures)


def test_plot_sectors_returns_its_artists(design):
    art = plots.plot_sectors(design)
    assert isinstance(art, plots.SectorArtists)
    assert isinstance(art.region, AxesImage)
    assert art.region in art.ax.get_images()
    # the shaded image is the mask of the slice
    sl = sectors.sector_slice(design, 0.0, num=301)
    np.testing.assert_array_equal(np.asarray(art.region.get_array()), sl.mask.astype(float))
    # one time-to-arrive line (Figure 8: 0.324 s) on edot = -e / T
    visible = [ln for ln in art.lines if ln.get_visible()]
    assert len(visible) == 1
    e, edot = visible[0].get_data()
    T = design.time_to_arrive()[0]
    np.testing.assert_allclose(np.asarray(edot), -np.asarray(e) / T)
    labels = [t.get_text() for t in art.line_labels if t.get_visible()]
    assert labels == ["time to arrive 0.324 s"]
    assert [t.get_text() for t in art.quadrant_labels] == ["I", "II", "III", "IV"]
    assert art.boundary is not None  # the zero contour of the slice
    assert art.legend is not None and len(art.legend.get_texts()) == 4
    assert "rad]" in art.ax.get_xlabel() and "rad/s]" in art.ax.get_ylabel()
    assert all(a is not None for a in art.artists)


def test_plot_sectors_restores_rcparams(design):
    before = rc_snapshot()
    plots.plot_sectors(design)
    with style.style_context():
        assert mpl.rcParams["axes.grid"] is True
    assert rc_snapshot() == before


def test_plot_sectors_restores_rcparams_on_error(design):
    before = rc_snapshot()
    with pytest.raises(ValueError, match="e_range"):
        plots.plot_sectors(design, e_range=(1.0, -1.0))
    assert rc_snapshot() == before


def test_plot_sectors_uses_the_given_axes(design):
    fig, (a0, a1) = plt.subplots(1, 2)
    n_figs = len(plt.get_fignums())
    art = plots.plot_sectors(design, ax=a1, int_e=5.0, legend=False)
    assert art.ax is a1 and art.legend is None
    assert len(plt.get_fignums()) == n_figs
    assert len(a0.get_images()) == 0 and len(a1.get_images()) == 1
    assert "5" in art.title.get_text()


def test_update_in_place(design):
    art = plots.plot_sectors(design)
    region, lines = art.region, list(art.lines)
    before = np.asarray(art.region.get_array()).copy()
    art.update(sectors.sector_slice(design, -10.0, num=301), design.sector_lines())
    assert art.region is region and art.lines == lines
    assert np.any(np.asarray(art.region.get_array()) != before)
    assert "-10" in art.title.get_text()


def test_no_warning_when_the_form_has_one_sign(design):
    """A window where x'Qx >= 0 everywhere: no boundary contour, and no matplotlib warning."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        art = plots.plot_sectors(design, e_range=(0.01, 0.3), edot_range=(0.0, 2.0))
    assert art.boundary is None
    assert np.all(np.asarray(art.region.get_array()) == 1.0)


def test_two_time_to_arrive_lines_for_a_velocity_component():
    A, B, C = srv02b.state_matrices()
    d = NPIDDesign(A, B, C, srv02b.K0_PRINTED, [[2.778, 33.33, 0.0]])
    art = plots.plot_sectors(d)
    n_lines = len(d.sector_lines())
    assert n_lines == sum(ln.get_visible() for ln in art.lines)
