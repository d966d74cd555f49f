"""symbolic layer: exact derivations with sympy (draws nothing).

* :mod:`.algebra` - symbolic matrices, exact identity checks, the exact Lyapunov solve of Eqn (13).
* :mod:`.theorems` - Theorems 1 and 2 (Eqns 14-18, 25), the bound of Eqn (27), integral
  augmentation (Eqn 28), Proposition 3 (Eqns 29-31).
* :mod:`.servo` - the SRV-02B in closed form: P, CPB, the time to arrive, Q_k1, the sinusoid's xi.
"""
