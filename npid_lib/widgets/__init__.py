"""Widgets layer: the dashboards (the only code that imports ipywidgets)."""
from .dashboards import Dashboard, LiveSweepDashboard, SectorExplorer, ipympl_figure, live_sweep, sector_explorer
