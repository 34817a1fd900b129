"""Loads on the structure: spectra, records, earthquakes, wind, vortex shedding.

- :mod:`~bva_lib.loads.spectra`: wind and ground spectra, transfer functions, peak factors;
- :mod:`~bva_lib.loads.earthquake`: recorded and synthetic ground motions;
- :mod:`~bva_lib.loads.monte_carlo`: Monte Carlo of the nonlinear model under random loads;
- :mod:`~bva_lib.loads.tower`: the tower's mode and its wind load;
- :mod:`~bva_lib.loads.vortex`: vortex shedding by EN 1991-1-4 Annex E;
- :mod:`~bva_lib.loads.load_case`: wind and earthquake load cases of a structure.
"""
