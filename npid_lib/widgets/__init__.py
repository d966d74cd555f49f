"""Widgets layer: the dashboards (the only code that imports ipywidgets).

``base``              the ipympl figure (:func:`ipympl_figure`), the :class:`Dashboard` base
                      class and the control builders
``sector_dashboard``  :func:`sector_explorer` (notebook 13), Figure 8 live
``sweep_dashboard``   :func:`live_sweep` (notebook 12), NPID against PID as m1 and the rest move
``snapshot``          :func:`with_snapshot`: a dashboard shown with a static picture saved beside it
"""
from .base import Dashboard, ipympl_figure
from .sector_dashboard import SectorExplorer, sector_explorer
from .snapshot import with_snapshot
from .sweep_dashboard import LiveSweepDashboard, live_sweep

__all__ = ["Dashboard", "LiveSweepDashboard", "SectorExplorer", "ipympl_figure", "live_sweep", "sector_explorer", "with_snapshot"]
