"""Systems and tolerances shared by the spatial model's, motion's and plane band's tests."""

import dataclasses

import numpy as np

from bva_lib import PAPER

TIGHT = {"method": "DOP853", "rtol": 1e-12, "atol": 1e-13}
TOWER = dataclasses.replace(PAPER, omega0_y=PAPER.omega0, n_y=PAPER.n_x)  # axisymmetric
MAST = dataclasses.replace(PAPER, omega0_y=1.21, n_y=0.02, nu=0.08, rbar=3.9, n_eta=0.25)

# a state well out of the plane, moving in every direction
START = np.array([0.02, -0.01, 0.3, 0.2, 0.1, 0.05, -0.1, 0.15])
