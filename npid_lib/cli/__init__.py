"""cli layer: ``python -m npid_lib <command>``, one module per command.

* :mod:`.main` - the parser, the dispatch and the one-line error report (exit status 2).
* :mod:`.design` - ``design``: the NPID design of Section 2.2 for the SRV-02B or a plant file.
* :mod:`.simulate` - ``simulate``: one tracking run's steady-state metrics.
* :mod:`.reproduce` - ``reproduce``: every figure and table of Section 6 into a folder.
"""
