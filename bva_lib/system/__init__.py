"""The system's definition, at the bottom of the library and written once.

- :mod:`~bva_lib.system.constants`: the ball's inertia factors, gravity and the limits of
  the model's domain;
- :mod:`~bva_lib.system.params`: the parameter set, its units and ranges, the paper's system;
- :mod:`~bva_lib.system.equivalent`: the mapping between the ball's setting and the
  equivalent tuned mass damper;
- :mod:`~bva_lib.system.outcome`: the result protocol (status, message, ``ok``);
- :mod:`~bva_lib.system.inputs`: files and mappings read strictly;
- :mod:`~bva_lib.system.validation`: the checks of user input;
- :mod:`~bva_lib.system.cache`: the build's cache of costly results.
"""
