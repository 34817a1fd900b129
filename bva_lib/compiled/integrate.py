"""Time integration with the model's domain limits as terminal events.

:func:`integrate` wraps :func:`scipy.integrate.solve_ivp`: each limit of the
model's domain is a named event function that falls through zero when the limit
is crossed; the integration stops at the first one and the result names it,
instead of returning states outside the model. An integrator failure is reported
as such (``status="failed"``), never as a domain exit.

Given the compiled kernel of the same equations (``kernel=(kind, parameters)``, see
:mod:`bva_lib.compiled.kernels`), DOP853 runs compiled (:mod:`bva_lib.compiled.dop853`):
the same algorithm, steps and events, at about a hundredth of the cost.
"""

from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from ..system.outcome import OK, Outcome

__all__ = ["Integration", "integrate", "OK", "FAILED"]

FAILED = "failed"


@dataclass(frozen=True)
class Integration(Outcome):
    """The outcome of :func:`integrate`.

    Attributes
    ----------
    status : str
        ``"ok"`` (reached the end of the span), the name of the event that
        stopped the integration, or ``"failed"`` (the integrator gave up).
    message : str
        A sentence on how it ended.
    t_event : float or None
        When the event occurred, s.
    t, y : ndarray
        The integrator's output times and states (at ``t_eval`` when given).
    solution : OdeSolution or DenseSolution or None
        Dense output over the integrated span (SciPy's, or
        :class:`bva_lib.compiled.dop853.DenseSolution` of the compiled route).
    """

    status: str
    message: str
    t_event: float | None
    t: np.ndarray
    y: np.ndarray
    solution: object = field(repr=False)

    @property
    def end(self):
        """The last time integrated, s."""
        return float(self.t[-1]) if self.t_event is None else self.t_event


def integrate(
    rhs,
    t_span,
    y0,
    *,
    events=None,
    rtol=1e-10,
    atol=1e-12,
    method="DOP853",
    t_eval=None,
    kernel=None,
    max_step=np.inf,
    breaks=0.0,
    break_origin=None,
):
    """Integrate dy/dt = rhs(t, y) over ``t_span``, stopping at the first domain event.

    Parameters
    ----------
    rhs : callable
        ``rhs(t, y)`` for :func:`scipy.integrate.solve_ivp`.
    t_span : (float, float)
        Start and end times, s.
    y0 : array_like
        Initial state.
    events : dict, optional
        ``{name: (function, message)}``: ``function(t, y)`` is positive inside the
        domain and crosses zero downwards at its limit; ``message`` is a format
        string with ``{t}`` describing the exit.
    rtol, atol, method, t_eval, max_step
        As in :func:`scipy.integrate.solve_ivp`.
    breaks : float
        The step of a sampled input's kinks, s (0: none). The compiled route ends a step
        at each of them (``breaks`` of :func:`bva_lib.compiled.dop853.run`); SciPy's takes
        it as the largest step, so that no kink is stepped over unseen.
    break_origin : float, optional
        The time of one kink, s (``break_origin`` of
        :func:`bva_lib.compiled.dop853.run`; default ``t_span[0]``).
    kernel : (int, ndarray), optional
        The compiled kernel of the same equations and events, ``(kind, parameters)``
        of :mod:`bva_lib.compiled.kernels`, its events in the order of ``events``: with
        ``method="DOP853"`` the integration runs compiled, and ``rhs`` and the event
        functions are not called.

    Returns
    -------
    Integration
    """
    events = events or {}
    if kernel is not None and method == "DOP853":
        return _integrate_compiled(
            kernel, t_span, y0, events, rtol, atol, t_eval, max_step, breaks, break_origin
        )
    if breaks > 0:
        max_step = min(max_step, breaks)
    functions = []
    for function, _ in events.values():
        function.terminal, function.direction = True, -1
        functions.append(function)
    result = solve_ivp(
        rhs,
        t_span,
        y0,
        method=method,
        rtol=rtol,
        atol=atol,
        events=functions or None,
        dense_output=True,
        t_eval=t_eval,
        max_step=max_step,
    )
    if result.status < 0:
        return Integration(
            FAILED,
            f"the integrator failed at t = {result.t[-1]:.6g} s: {result.message}",
            None,
            result.t,
            result.y,
            result.sol,
        )
    status, t_event = OK, None
    for name, times in zip(events, result.t_events or [], strict=True):
        if len(times) and (t_event is None or times[0] < t_event):
            status, t_event = name, float(times[0])
    if status == OK:
        message = f"completed: t = {result.t[-1]:.6g} s inside the model's domain"
    else:
        message = events[status][1].format(t=t_event)
    return Integration(status, message, t_event, result.t, result.y, result.sol)


def _integrate_compiled(
    kernel, t_span, y0, events, rtol, atol, t_eval, max_step, breaks, break_origin
):
    from . import dop853

    kind, parameters = kernel
    run = dop853.run(
        kind,
        parameters,
        len(events),
        t_span,
        y0,
        rtol=rtol,
        atol=atol,
        t_eval=t_eval,
        max_step=max_step,
        breaks=breaks,
        break_origin=break_origin,
    )
    if t_eval is None or run.code == dop853.FAILED_CODE:  # the steps (where it failed)
        t, y = run.ts, run.states.T
    else:
        t, y = np.asarray(t_eval, dtype=float)[: len(run.y_eval)], run.y_eval.T
    if run.code == dop853.FAILED_CODE:
        why = (
            f"the root search of the event {list(events)[run.which]!r} failed"
            if run.which >= 0
            else "Required step size is less than spacing between numbers."
        )
        return Integration(
            FAILED,
            f"the integrator failed at t = {run.t_end:.6g} s: {why}",
            None,
            t,
            y,
            run.solution,
        )
    if run.code == dop853.EVENT_CODE:
        name = list(events)[run.which]
        return Integration(
            name, events[name][1].format(t=run.t_end), float(run.t_end), t, y, run.solution
        )
    end = t[-1] if len(t) else run.ts[-1]
    return Integration(
        OK,
        f"completed: t = {end:.6g} s inside the model's domain",
        None,
        t,
        y,
        run.solution,
    )
