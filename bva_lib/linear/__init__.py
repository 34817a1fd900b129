"""The linear model: the amplitude-frequency characteristic and the tunings.

- :mod:`~bva_lib.linear.afc`: the linear AFC and its peaks;
- :mod:`~bva_lib.linear.fixed_points`: the fixed points and the equal-height curves of the
  paper's graphical method;
- :mod:`~bva_lib.linear.optimal`: the tunings (graphical, minimax, H2, Den Hartog, ...).
"""
