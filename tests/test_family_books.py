"""The whole book executed for structures across the family, its numbers checked by other routes.

Every chapter that depends on the system (02 to 13; chapter 01 derives the equations and chapter 14
designs for a tower file, so neither takes a system) is executed by papermill, as ``make book
PARAMS=...`` does, for structure files of ``examples/family/`` chosen to reach the family's
corners: a slow tower with a heavy ball, a well damped carrier and a strong force; a stiff mast
with a very light ball, a lightly damped carrier and a weak force; a badly detuned given absorber;
and the tall tower with the ball radius a user first thinks of, at which chapter 03 once stopped. A
ball damped so much that the paper's first tuning step has no solution runs chapters 02 and 03
only. The tower's complete site is built, and checked as a site, in ``test_params_build.py``.

The chapters run in the background on two processes, after the paper's book
(``other_books``), while the library tests run. The costliest searches (chapters 07, 08, 09,
11, 12 and 13) are given smaller budgets there, through their own parameters
(``other_books.LIGHTER``): the budget bounds their cost, and the words they print when a
budget stops a search are checked too.

What the chapters print is then checked against computations written here: the linear
AFC solved directly from the linearised equations, the fixed frequencies from their
formula, the equal heights the tuning steps claim, the minimax property of the tuned
absorber, and the friction the harmonic balance reports against a time integration from
rest.
"""

import math
import re

import numpy as np
import other_books
import pytest
from conftest import ROOT, load_script
from pages import page_faults
from scipy.optimize import minimize_scalar

FAMILY = ROOT / "examples" / "family"
glued = load_script("build_book").glued_values
SYSTEMS = [*other_books.FAMILY_SYSTEMS, "tall_tower_given"]


@pytest.fixture(scope="module")
def books():
    """Executed chapters and failures by system, from the background (``other_books``).

    The tall tower's chapters are those of its complete site (``test_params_build.py``).
    """
    books = {name: other_books.result(name) for name in other_books.FAMILY_SYSTEMS}
    executed = other_books.result("site").parent / "executed"
    stems = [notebook.stem for notebook in other_books.family_chapters()]
    books["tall_tower_given"] = ({stem: executed / f"{stem}.ipynb" for stem in stems}, {})
    return books


def system_params(name):
    from bva_lib.design.structure import load_structure

    return load_structure(FAMILY / f"{name}.yaml")[1]


# ------------------------------------------------- the linear model, solved here directly


def amplitude(p, omega):
    """Carrier amplitude of the linearised equations, solved as a 2x2 complex system.

    (1 + nu) x'' + 2 n_x x' + omega0^2 x - nu rbar eta'' = f0 sin(omega t),
    -x'' + 1.4 rbar eta'' + 2 n_eta rbar eta' + g eta = 0.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    w2, iw = omega**2, 1j * omega
    a11 = -w2 * (1 + p.nu) + iw * 2 * p.n_x + p.omega0**2
    a12 = w2 * p.nu * p.rbar
    a21 = w2
    a22 = -w2 * 1.4 * p.rbar + iw * 2 * p.n_eta * p.rbar + p.g
    return np.abs(p.f0 * a22 / (a11 * a22 - a12 * a21))


def peak(p):
    """The largest maximum of :func:`amplitude`: a dense grid, then each maximum refined."""
    omega = np.linspace(0.3 * p.omega0, 2.0 * p.omega0, 40001)
    a = amplitude(p, omega)
    best = 0.0
    for i in np.flatnonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:])) + 1:
        found = minimize_scalar(
            lambda w: -amplitude(p, w)[0],
            bounds=(omega[i - 1], omega[i + 1]),
            method="bounded",
            options={"xatol": 1e-12},
        )
        best = max(best, -found.fun)
    return best


def fixed_points(nu, omega0):
    root = math.sqrt(nu / (2 + nu))
    return tuple(omega0 * math.sqrt((1 + s * root) / (1 + nu)) for s in (-1, 1))


# --------------------------------------------------------------------------------- tests


@pytest.mark.parametrize("name", SYSTEMS)
def test_every_chapter_executes_and_shows_no_error_nan_warning_or_progress_bar(books, name):
    executed, errors = books[name]
    assert not errors, errors
    assert len(executed) == len(other_books.family_chapters())
    faults = [fault for path in executed.values() for fault in page_faults(path)]
    assert not faults, faults


@pytest.mark.parametrize("name", SYSTEMS)
def test_the_linear_afc_agrees_with_a_direct_solve(books, name):
    p = system_params(name).params
    values = glued(books[name][0]["02_linear_afc"])
    bare = p.f0 / (2 * p.n_x * math.sqrt(p.omega0**2 - p.n_x**2))
    assert values["peak_bare"] == pytest.approx(bare, rel=1e-9)
    assert values["peak_tuned"] == pytest.approx(peak(p), rel=1e-6)
    assert values["reduction"] == pytest.approx(bare / peak(p), rel=1e-6)


@pytest.mark.parametrize("name", SYSTEMS)
def test_the_tuning_steps_find_equal_heights_or_say_there_are_none(books, name):
    import dataclasses

    p = system_params(name).params
    values = glued(books[name][0]["03_optimum_tuning"])
    omega1, omega2 = fixed_points(p.nu, p.omega0)
    assert values["omega1"] == pytest.approx(omega1, rel=1e-12)
    assert values["omega2"] == pytest.approx(omega2, rel=1e-12)
    steps = [
        ("rbar_opt", "rbar", "n_eta_held", "n_eta"),
        ("n_eta_opt", "n_eta", "rbar_held", "rbar"),
    ]
    for found, field, held, held_field in steps:
        value = values.get(found)
        if isinstance(value, float) and math.isfinite(value):
            setting = dataclasses.replace(p, **{field: value, held_field: values[held]})
            a1, a2 = amplitude(setting, [omega1, omega2])
            assert a1 == pytest.approx(a2, rel=1e-6), found
        else:  # no crossing: the chapter must say so
            words = values["step1_outcome" if field == "rbar" else "step2_outcome"]
            assert "no" in words and "nan" not in words, words


@pytest.mark.parametrize("name", SYSTEMS)
def test_the_absorber_is_the_file_s_or_a_minimax_optimum(books, name):
    import dataclasses

    structure = system_params(name)
    p = structure.params
    message = glued(books[name][0]["02_linear_afc"])["absorber_setting"]
    shown = re.search(r"R̄ = ([\d.e+-]+) m, n_η = ([\d.e+-]+) 1/s", message)
    assert float(shown[1]) == pytest.approx(p.rbar, rel=5e-4)
    assert float(shown[2]) == pytest.approx(p.n_eta, rel=5e-4)
    if structure.tuning is None:
        assert "given" in message
        return
    assert structure.tuning in message
    best = peak(p)
    for rbar_factor in (0.98, 1.0, 1.02):
        for n_eta_factor in (0.9, 1.0, 1.1):
            other = dataclasses.replace(p, rbar=rbar_factor * p.rbar, n_eta=n_eta_factor * p.n_eta)
            assert peak(other) >= best * (1 - 1e-9), (rbar_factor, n_eta_factor)


@pytest.mark.parametrize("name", SYSTEMS)
def test_the_friction_over_frequency_agrees_with_a_time_integration(books, name):
    import bva_lib

    p = system_params(name).params
    values = glued(books[name][0]["05_friction_frequency"])
    omega = values["omega_at_mu_max"]
    state = bva_lib.steady_state(p, omega, max_periods=3000)
    assert state.converged, state.message
    assert values["mu_band_max"] == pytest.approx(state.mu_max, rel=2e-3)


def test_a_tuning_step_without_a_solution_is_said_in_words(tmp_path):
    """A given ball damped far too much: no rbar gives equal heights, and chapter 03 says so.

    The claim is checked here on the directly solved AFC: with the file's n_eta, A1 stays
    above A2 over the whole range of rbar the chapter says it searched.
    """
    import dataclasses

    build_book = load_script("build_book")
    structure = system_params("overdamped")
    system, p = build_book_system("overdamped"), structure.params
    chapters = build_book.source_notebooks()[1:3]  # 02 (glued by the results page) and 03
    for notebook in chapters:
        build_book.execute_notebooks(
            tmp_path / notebook.stem,
            notebooks=[notebook],
            parameters={"system": system},
            quiet=True,
        )
    path = tmp_path / "03_optimum_tuning" / "03_optimum_tuning.ipynb"
    values = glued(path)
    assert "rbar_opt" not in values and "n_eta_opt" not in values
    for key in ("step1_outcome", "step2_outcome"):
        assert "no solution" in values[key] and "nan" not in values[key], values[key]
    assert not page_faults(path), page_faults(path)
    omega1, omega2 = fixed_points(p.nu, p.omega0)
    scale = p.g / (1.4 * p.omega0**2)
    for rbar in np.geomspace(1e-3 * scale, 1e3 * scale, 2001):
        a1, a2 = amplitude(dataclasses.replace(p, rbar=rbar), [omega1, omega2])
        assert a1 > a2, rbar
    executed = tmp_path / "executed"
    executed.mkdir()
    for notebook in chapters:
        (executed / f"{notebook.stem}.ipynb").write_bytes(
            (tmp_path / notebook.stem / f"{notebook.stem}.ipynb").read_bytes()
        )
    page = build_book.system_results_page(executed, FAMILY / "overdamped.yaml")
    assert "omega1:#.4g" in page and "rbar_opt" not in page and "peak_tuned:" in page


def build_book_system(name):
    from bva_lib.design.structure import load_structure

    return load_structure(FAMILY / f"{name}.yaml")[0]
