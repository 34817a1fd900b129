"""A carrier that moves in y and the orbits the compiled routes are checked on."""

import numpy as np

import bva_lib
from bva_lib import PAPER

MAST = bva_lib.system_from({"omega0_y": 1.1 * PAPER.omega0, "n_y": 0.02}, base=PAPER)
"""A mast: the carrier also moves in y, a little stiffer than in x."""


def orbit_stack(params, harmonics=7, size=4, seed=16):
    """A ball's balance, ``size`` states scattered about an orbit, their frequencies, times."""
    from bva_lib.rolling.orbits import BallHarmonicBalance

    hb = BallHarmonicBalance(params, harmonics=harmonics)
    omega = 1.2 * params.omega0
    z = hb.solve(omega, hb.linear_guess(omega)).x
    rng = np.random.default_rng(seed)
    stack = z + 0.2 * rng.normal(size=(size, hb.size)) * np.max(np.abs(z))
    frequencies = rng.uniform(0.7, 1.6, size) * params.omega0
    times = rng.uniform(0.0, 10.0, (size, 9))
    return hb, stack, frequencies, times
