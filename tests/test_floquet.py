"""The stack exponential of the Floquet route (bva_lib.numerics.floquet) against SciPy's expm."""

import numpy as np

from bva_lib.numerics.floquet import expm_stack


def test_stack_exponential_against_scipy():
    from scipy.linalg import expm

    rng = np.random.default_rng(5)
    for scale in (0.01, 0.5, 3.0):
        a = rng.normal(scale=scale, size=(8, 4, 4))
        expected = np.array([expm(m) for m in a])
        np.testing.assert_allclose(expm_stack(a), expected, rtol=1e-12, atol=1e-12)
