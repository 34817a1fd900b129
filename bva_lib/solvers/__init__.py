"""Solvers that know nothing of the ball: each takes equations and returns a result
object with a ``status`` and a ``message``, in the manner of SciPy's ``OdeResult``.

- :mod:`~bva_lib.solvers.integrate`: :func:`scipy.integrate.solve_ivp` with terminal
  domain events;
- :mod:`~bva_lib.solvers.dop853`: the same DOP853 algorithm compiled by Numba, for the
  compiled kernels of the model's equations (:mod:`bva_lib.system.kernels`), the one
  solver that knows which equations it integrates;
- :mod:`~bva_lib.solvers.newton`: Newton's method on a residual with its Jacobian;
- :mod:`~bva_lib.solvers.harmonic_balance`: the Fourier-Galerkin (AFT) residual of a
  second-order system M(q) q'' = f(t, q, q') and its derivatives;
- :mod:`~bva_lib.solvers.continuation`: pseudo-arclength continuation of any residual
  in one parameter;
- :mod:`~bva_lib.solvers.ball_balance`: the same Newton and continuation steps compiled
  for the ball's harmonic balance (the second solver that knows its equations);
- :mod:`~bva_lib.solvers.numba_cache`: the compiled code that calls the kernels, removed
  from Numba's cache when they change;
- :mod:`~bva_lib.solvers.floquet`: monodromy matrix and Floquet multipliers of a
  periodic linear system by a fourth-order Magnus integrator (its product compiled).
"""
