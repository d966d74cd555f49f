"""npid_lib: NPID control after Armstrong, Neevel & Kusik, ICRA 1999.

The package is built in layers; a module may import only from its own layer and the layers
listed before it (``tests/test_layers.py`` reads every import and holds the rule):

===============  =====================================================================  ===========
layer            holds                                                                  draws?
===============  =====================================================================  ===========
``_checks``      input checks shared by everything (each error names its parameter)      no
``paper``        the published numbers with their sources; the SRV-02B data (Table 1,   no
                 Eqns 32-33)
``theory``       NPIDDesign (Eqns 6-17, 27, 31), sectors and the fraction of state       no
                 space (Figure 8), reference trajectories, the ideal regulator/tracking
                 loop (smooth or switched), the phase rule of Eqn (3)      (numpy/scipy)
``symbolic``     exact derivations with sympy: Theorems 1-2, Eqns 27-31, servo closed    no
                 forms
``servo``        the simulated SRV-02B: plant, controller, RunSettings, the compiled     no
                 loop (numba), the steady-state metrics
``experiments``  the Section 6 experiments and the live-sweep numbers (numbers only)     no
``plots``        one style and palette, and the plot helpers (matplotlib)                yes
``widgets``      the dashboards (the only code that imports ipywidgets)                  yes
``reproduce``    experiments + plots -> files                                            yes
``cli``          the command line, one module per command                                prints
===============  =====================================================================  ===========

The maths layers (``_checks`` to ``experiments``) never import matplotlib, ipywidgets, plots
or widgets; plots never import widgets; there are no import cycles.
"""
__version__ = "0.1.0"
