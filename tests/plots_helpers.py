"""What the plots tests share: the Agg backend, the paper's design, closing figures, an rcParams snapshot.

A test module imports the fixtures it uses by name (``from plots_helpers import close_figures,
design, rc_snapshot``); pytest then finds them in that module.
"""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib as mpl  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from npid_lib.theory.design import paper_design  # noqa: E402


@pytest.fixture(scope="module")
def design():
    """The NPIDDesign of Section 6."""
    return paper_design()


@pytest.fixture(autouse=True)
def close_figures():
    """Close every figure a test opened."""
    yield
    plt.close("all")


def rc_snapshot() -> dict:
    """rcParams without the backend, to check that a helper restores what it changed."""
    return {k: v for k, v in mpl.rcParams.copy().items() if k != "backend"}
