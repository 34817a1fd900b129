"""The result protocol (bva_lib.system.outcome): one vocabulary, described, and ``ok``."""

import dataclasses

import numpy as np
import pytest

from bva_lib.numerics.newton import newton
from bva_lib.numerics.settle import Settling
from bva_lib.system import outcome


def test_every_status_is_described_once():
    names = [name for name in outcome.__all__ if name not in ("STATUSES", "Outcome")]
    words = [getattr(outcome, name) for name in names if isinstance(getattr(outcome, name), str)]
    assert len(set(words)) == len(words)  # no two names for one word
    assert set(outcome.STATUSES) == set(words)
    assert all(outcome.STATUSES[word] for word in words)
    assert (
        set(outcome.DOMAIN_EXITS) <= set(words) and outcome.LEFT_DOMAIN not in outcome.DOMAIN_EXITS
    )


@dataclasses.dataclass
class Result(outcome.Outcome):
    status: str


@pytest.mark.parametrize("status", sorted(outcome.STATUSES))
def test_ok_only_for_ok(status):
    assert Result(status).ok is (status == outcome.OK)


def test_the_solvers_results_speak_it():
    converged = newton(lambda x, jac: (x - 3.0, np.eye(1)) if jac else x - 3.0, [0.0], tol=1e-12)
    assert converged.ok and converged.status == outcome.OK and converged.x[0] == 3.0
    stopped = Settling(outcome.NOT_CONVERGED, "not yet", None, 10, 0.1)
    assert not stopped.ok
