"""The equations of motion, from which every study takes its equations.

- :mod:`~bva_lib.dynamics.model`: mass matrix, forces and contact force of the planar model,
  its energy and its linearisation;
- :mod:`~bva_lib.dynamics.contact`: the paper's formulas (6.4)-(6.7) for the contact force
  and the friction needed for rolling;
- :mod:`~bva_lib.dynamics.spatial_model`: the ball out of its plane, by Lagrange's and by
  Newton-Euler's equations.
"""
