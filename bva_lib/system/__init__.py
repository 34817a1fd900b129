"""The system's definition, at the bottom of the library and written once.

- :mod:`~bva_lib.system.params`: the parameter set, its units and ranges, the paper's system;
- :mod:`~bva_lib.system.model`: mass matrix, forces and contact force, from which every
  solver takes its equations;
- :mod:`~bva_lib.system.kernels`: the same equations as compiled scalar kernels, for the
  compiled integrator and the harmonic balance (tested against :mod:`~bva_lib.system.model`);
- :mod:`~bva_lib.system.contact`: the paper's formulas (6.4)-(6.7) for the contact force
  and the friction rolling needs;
- :mod:`~bva_lib.system.validation`: the checks of user input.
"""
