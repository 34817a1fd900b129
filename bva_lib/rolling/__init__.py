"""The rolling ball's nonlinear response.

- :mod:`~bva_lib.rolling.steady`: simulations in time and steady states from rest;
- :mod:`~bva_lib.rolling.thresholds`: sweeps, detachment and domain thresholds, time windows;
- :mod:`~bva_lib.rolling.orbits`: the ball's harmonic balance and its periodic orbits;
- :mod:`~bva_lib.rolling.response`: the frequency response followed by continuation;
- :mod:`~bva_lib.rolling.records`: the response to a sampled ground motion or force;
- :mod:`~bva_lib.rolling.backbone`, :mod:`~bva_lib.rolling.decay`: the free ball.
"""
