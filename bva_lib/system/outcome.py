"""The result protocol: one vocabulary of statuses, a message, and an ``ok`` flag.

Every solver and study of the library returns a result with a ``status`` taken from the words
below, a ``message`` that says in a sentence what happened, and ``ok``, true when the computation
finished with numbers the reader may use, in the manner of SciPy's ``OdeResult``
(:func:`scipy.integrate.solve_ivp`) and its table of messages. A result whose status is not
:data:`OK` carries no numbers (NaN) or says why its numbers stop where they stop.
"""

__all__ = [
    "OK",
    "EQUATOR",
    "DETACHED",
    "LEFT_DOMAIN",
    "DOMAIN_EXITS",
    "NOT_PLANAR",
    "SOLVER_FAILED",
    "NOT_CONVERGED",
    "BUDGET",
    "STATUSES",
    "Outcome",
]

OK = "ok"
"""Finished inside the model's domain (converged, completed, settled)."""

EQUATOR = "equator"
"""The ball reached the cavity's equator (``|eta|`` = pi/2 in its plane, a polar angle of
pi/2 out of it), where the model ends."""

DETACHED = "detached"
"""The normal reaction fell to zero, and the ball leaves the cavity's surface."""

LEFT_DOMAIN = "left_domain"
"""The ball left the model's domain (the equator or detachment) somewhere in a search."""

DOMAIN_EXITS = (EQUATOR, DETACHED)
"""The statuses of a motion that leaves the model's domain."""

NOT_PLANAR = "not_planar"
"""A planar orbit asked for is unstable out of its plane."""

SOLVER_FAILED = "solver_failed"
"""A numerical method failed (a step size, a singular Jacobian, a non-finite value)."""

NOT_CONVERGED = "not_converged"
"""An iteration stopped before its tolerance was met."""

BUDGET = "budget"
"""Stopped at its budget of evaluations, seconds or periods (a search keeps its best result
so far; a cell of a sweep that the budget left out has no numbers)."""

STATUSES = {
    OK: "finished inside the model's domain",
    EQUATOR: "the ball reached the cavity's equator, outside the model",
    DETACHED: "the normal reaction fell to zero, the ball detaches, outside the model",
    LEFT_DOMAIN: "the ball left the model's domain",
    NOT_PLANAR: "the planar orbit is unstable out of its plane",
    SOLVER_FAILED: "a numerical method failed",
    NOT_CONVERGED: "the iteration did not converge",
    BUDGET: "stopped at its budget",
}
"""What each status means, in a few words (a result's ``message`` says more)."""


class Outcome:
    """The protocol's ``ok`` flag, for a result with a ``status`` attribute.

    A result class inherits it beside its own fields ``status`` and ``message``.
    """

    @property
    def ok(self):
        """True when ``status`` is :data:`OK`."""
        return self.status == OK
