"""The ball that may slide: stick-slip simulations, steady states and sweeps.

- :mod:`~bva_lib.sliding.sliding`: simulations, steady states and records with Coulomb
  friction;
- :mod:`~bva_lib.sliding.sliding_sweeps`: peak and band sweeps over the friction coefficient.
"""
