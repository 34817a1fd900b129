"""The ball out of its plane: stability of the planar orbits and spatial motion.

- :mod:`~bva_lib.spatial.plane_band`: where a planar orbit is unstable out of its plane;
- :mod:`~bva_lib.spatial.spatial_motion`: spatial simulations, steady states and checks.
"""
