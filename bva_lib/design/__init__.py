"""Designing an absorber for a real structure.

- :mod:`~bva_lib.design.structure`: the engineer's structure in, tuned for it;
- :mod:`~bva_lib.design.nonlinear_tuning`: the nonlinear optimum;
- :mod:`~bva_lib.design.design_map`: maps of the nonlinear peak over settings;
- :mod:`~bva_lib.design.sizing`: the ball, cavity and damper for a structure;
- :mod:`~bva_lib.design.materials`: friction pairs and their sources;
- :mod:`~bva_lib.design.added_damping`: the absorber's damping at an amplitude;
- :mod:`~bva_lib.design.tower_file`: the tower file;
- :mod:`~bva_lib.design.design_cases`: the load cases of a design basis;
- :mod:`~bva_lib.design.design_basis`: the checks, the governing cases and the design basis.
"""
