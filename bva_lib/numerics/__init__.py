"""Numerical methods that know nothing of the ball: each takes equations and returns a
result with a ``status`` and a ``message``, in the manner of SciPy's ``OdeResult``.

- :mod:`~bva_lib.numerics.newton`: Newton's method on a residual with its Jacobian;
- :mod:`~bva_lib.numerics.harmonic_balance`: the Fourier-Galerkin (AFT) residual of a
  second-order system M(q) q'' = f(t, q, q') and its derivatives;
- :mod:`~bva_lib.numerics.continuation`: pseudo-arclength continuation of any residual
  in one parameter;
- :mod:`~bva_lib.numerics.floquet`: monodromy matrix and Floquet multipliers of a
  periodic linear system by a fourth-order Magnus integrator;
- :mod:`~bva_lib.numerics.settle`: run a simulation period by period until it repeats.
"""
