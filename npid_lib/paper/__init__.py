"""paper layer: what the paper prints, as data (nothing computed here).

* :mod:`.published` - every published number with where it is printed and how precisely.
* :mod:`.srv02b` - the SRV-02B of Section 6: Table 1, Eqn (32), the state model of Eqn (33), K0, K1.
"""
