"""npid_lib: NPID control after Armstrong, Neevel & Kusik, ICRA 1999."""
__version__ = "0.1.0"
