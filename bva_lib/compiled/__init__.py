"""The ball's equations compiled by Numba, and the solvers compiled with them.

- :mod:`~bva_lib.compiled.kernels`: the equations of motion as compiled scalar kernels
  (planar rolling, slipping, spatial; tested against :mod:`bva_lib.dynamics.model`);
- :mod:`~bva_lib.compiled.dop853`: the DOP853 algorithm compiled with the kernels;
- :mod:`~bva_lib.compiled.integrate`: time integration with terminal domain events, by
  the compiled integrator or :func:`scipy.integrate.solve_ivp`;
- :mod:`~bva_lib.compiled.ball_balance`: Newton and continuation steps compiled for the
  ball's harmonic balance;
- :mod:`~bva_lib.compiled.numba_cache`: compiled code removed from Numba's cache when the
  kernels change.
"""
