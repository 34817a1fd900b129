"""EN 1991-1-4 Annex E vortex shedding (bva_lib.loads.vortex) against the standard's
formulas worked by hand here, the Annex's table corners, and a published worked case."""

import math

import pytest
from scipy.optimize import brentq

from bva_lib.loads import vortex

# A published worked case (a steel chimney): b, n, St, l, m_e, delta, rho
B, N, ST, L, M_E, DELTA, RHO = 1.0, 1.2, 0.18, 30.0, 250.0, 0.012, 1.25
FAST = 40.0  # a mean speed at the top far above v_crit: c_lat = c_lat,0 (Table E.3)
COMMON = dict(width=B, height=L, frequency=N, equivalent_mass=M_E, mean_speed_at_top=FAST)


# ------------------------------------------------------------- the standard, by hand


def hand_clat0(re):
    """Figure E.2 read as straight lines on a log-Re axis between its corners."""
    if re <= 3e5:
        return 0.7
    if re <= 5e5:
        return 0.7 + (0.2 - 0.7) * math.log(re / 3e5) / math.log(5e5 / 3e5)
    if re <= 5e6:
        return 0.2
    if re <= 1e7:
        return 0.2 + (0.3 - 0.2) * math.log(re / 5e6) / math.log(1e7 / 5e6)
    return 0.3


def hand_lj(y_over_b):
    """Table E.4."""
    if y_over_b < 0.1:
        return 6.0
    if y_over_b > 0.6:
        return 12.0
    return 4.8 + 12.0 * y_over_b


def hand_kw(lj_over_b, lam):
    """(E.8), a cantilever, at most 0.6."""
    r = lj_over_b / lam
    return min(3.0 * r * (1.0 - r + r * r / 3.0), 0.6)


def hand_ka(re):
    """Table E.6, K_a,max of a circle, log-linear between its values."""
    if re <= 1e5:
        return 2.0
    if re <= 5e5:
        return 2.0 + (0.5 - 2.0) * math.log(re / 1e5) / math.log(5.0)
    if re <= 1e6:
        return 0.5 + (1.0 - 0.5) * math.log(re / 5e5) / math.log(2.0)
    return 1.0


def hand_method_two(b, h, st, sc, m_e, k_a, c_c=0.02, a_l=0.4, rho=1.25):
    """(E.14)-(E.17), the root in its cancellation-free form c2 / (sqrt(c1^2 + c2) - c1)."""
    c1 = a_l**2 / 2 * (1 - sc / (4 * math.pi * k_a))
    c2 = rho * b**2 / m_e * a_l**2 / k_a * c_c**2 / st**4 * b / h
    root = math.sqrt(c1 * c1 + c2)
    variance = c1 + root if c1 >= 0 else c2 / (root - c1)
    k_p = math.sqrt(2) * (1 + 1.2 * math.atan(0.75 * (sc / (4 * math.pi * k_a)) ** 4))
    return k_p * b * math.sqrt(variance), c1


def hand_method_one_fixed_point(b, lam, st, sc, c_lat, k=0.13):
    """y = b K K_w(L_j(y / b)) c_lat / (St^2 Sc), solved with brentq on (0, b]."""

    def gap(y):
        return y - b * k * hand_kw(hand_lj(y / b), lam) * c_lat / (st * st * sc)

    return brentq(gap, 1e-9, 10 * b, xtol=1e-15, rtol=1e-14)


# ------------------------------------------------------------- the worked case


def test_the_worked_chimney_case():
    v_crit = vortex.critical_speed(B, N, ST)
    assert v_crit == pytest.approx(6.67, abs=5e-3)
    assert v_crit == pytest.approx(1.0 * 1.2 / 0.18, rel=1e-12)
    re = vortex.reynolds_number(B, v_crit)
    assert re == pytest.approx(4.44e5, abs=5e2)
    assert re == pytest.approx(B * (B * N / ST) / 15e-6, rel=1e-12)
    c_lat0 = vortex.basic_lateral_coefficient(re)
    assert c_lat0 == pytest.approx(0.315, abs=1e-3)  # the transition of Figure E.2
    assert c_lat0 == pytest.approx(hand_clat0(re), rel=1e-12)
    sc = vortex.scruton_number(DELTA, M_E, B, RHO)
    assert sc == pytest.approx(4.80, rel=1e-12)  # 2 0.012 250 / (1.25 1^2)
    # the first pass: L_j / b = 6, lambda = 30
    assert vortex.correlation_factor(6.0, L / B) == pytest.approx(0.4880, abs=1e-4)
    first = 0.13 * 0.4880 * c_lat0 / (ST**2 * sc) * B
    assert first == pytest.approx(0.1286, abs=1e-4)
    # converged: L_j / b = 4.8 + 12 y / b
    y = vortex.method_one(B, L, ST, sc, c_lat0)
    assert y == pytest.approx(0.1357, abs=1e-4)
    assert y == pytest.approx(hand_method_one_fixed_point(B, L / B, ST, sc, c_lat0), rel=1e-9)
    length = vortex.correlation_length(y / B)
    assert length == pytest.approx(6.428, abs=1e-3)
    assert vortex.correlation_factor(length, L / B) == pytest.approx(0.5149, abs=1e-4)


def test_the_worked_case_through_vortex_amplitude():
    result = vortex.vortex_amplitude("method 1", DELTA, **COMMON)
    assert result.amplitude == pytest.approx(0.1357, abs=1e-4)
    assert result.log_decrement == DELTA
    assert result.scruton == pytest.approx(4.8, rel=1e-12)
    assert result.converged


def test_method_two_on_the_worked_case_by_hand():
    re = B * (B * N / ST) / 15e-6
    sc = 2 * DELTA * M_E / (RHO * B**2)
    expected, c1 = hand_method_two(B, L, ST, sc, M_E, hand_ka(re))
    assert c1 > 0
    assert vortex.method_two(B, L, ST, sc, M_E, re) == pytest.approx(expected, rel=1e-10)
    result = vortex.vortex_amplitude("method 2", DELTA, **COMMON)
    assert result.amplitude == pytest.approx(expected, rel=1e-10)


# ------------------------------------------------------------- the tables


@pytest.mark.parametrize(
    "re, expected",
    [
        (1e4, 0.7),
        (3e5, 0.7),
        (4e5, 0.7 - 0.5 * math.log(4 / 3) / math.log(5 / 3)),
        (5e5, 0.2),
        (1e6, 0.2),
        (5e6, 0.2),
        (7e6, 0.2 + 0.1 * math.log(1.4) / math.log(2.0)),
        (1e7, 0.3),
        (1e9, 0.3),
    ],
)
def test_the_basic_lateral_coefficient_of_a_circle(re, expected):
    assert vortex.basic_lateral_coefficient(re) == pytest.approx(expected, abs=1e-12)
    assert vortex.basic_lateral_coefficient(re, "square") == 1.1


@pytest.mark.parametrize(
    "ratio, factor",
    [(0.2, 1.0), (0.83, 1.0), (1.0, 3 - 2.4), (1.2, 3 - 2.88), (1.25, 0.0), (2.0, 0.0)],
)
def test_the_lateral_coefficient_of_table_e3(ratio, factor):
    assert vortex.lateral_coefficient(0.5, ratio * 10.0, 10.0) == pytest.approx(
        factor * 0.5, abs=1e-12
    )


@pytest.mark.parametrize(
    "y, expected", [(0.0, 6.0), (0.05, 6.0), (0.1, 6.0), (0.3, 8.4), (0.6, 12.0), (2.0, 12.0)]
)
def test_the_correlation_length_of_table_e4(y, expected):
    assert vortex.correlation_length(y) == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("length, lam", [(6.0, 30.0), (6.0, 60.0), (12.0, 100.0), (1.0, 50.0)])
def test_the_correlation_factor_of_a_cantilever(length, lam):
    r = length / lam
    assert vortex.correlation_factor(length, lam) == pytest.approx(
        3 * r * (1 - r + r * r / 3), rel=1e-12
    )


def test_the_correlation_factor_is_capped_at_0_6():
    # 3 r (1 - r + r^2/3) passes 0.6 near r = 0.255
    assert vortex.correlation_factor(6.0, 20.0) == 0.6
    assert vortex.correlation_factor(12.0, 5.0) == 0.6
    assert vortex.correlation_factor(5.0, 20.0) == pytest.approx(0.75 * (0.75 + 1 / 48), rel=1e-12)


def test_method_two_constants_of_a_square_section():
    b, h, st, m_e = 2.0, 50.0, 0.12, 800.0
    sc = vortex.scruton_number(0.03, m_e, b)
    expected, _ = hand_method_two(b, h, st, sc, m_e, k_a=6.0, c_c=0.04, a_l=0.4)
    assert vortex.method_two(b, h, st, sc, m_e, 1e6, "square") == pytest.approx(
        expected, rel=1e-10
    )


@pytest.mark.parametrize("re", [5e4, 1e5, 2e5, 5e5, 7e5, 1e6, 1e7])
def test_method_two_takes_k_a_of_table_e6(re):
    sc = 3.0
    expected, _ = hand_method_two(B, L, ST, sc, M_E, hand_ka(re))
    assert vortex.method_two(B, L, ST, sc, M_E, re) == pytest.approx(expected, rel=1e-10)


def test_method_two_with_zero_damping_tends_to_the_limiting_amplitude():
    # Sc = 0: c1 = a_L^2 / 2, and with c2 << c1^2 sigma / b -> a_L, k_p -> sqrt(2)
    amplitude = vortex.method_two(B, 1e6, ST, 0.0, 1e9, 1e6)
    assert amplitude == pytest.approx(math.sqrt(2) * 0.4 * B, rel=1e-6)


# ------------------------------------------------------------- the damping as a function


def test_a_constant_function_gives_the_same_as_the_number():
    for method in ("method 1", "method 2"):
        number = vortex.vortex_amplitude(method, DELTA, **COMMON)
        function = vortex.vortex_amplitude(method, lambda y: DELTA, **COMMON)
        assert function.converged
        assert function.amplitude == pytest.approx(number.amplitude, rel=1e-8)
        assert function.log_decrement == pytest.approx(DELTA, rel=1e-12)
        assert function.scruton == pytest.approx(number.scruton, rel=1e-12)


def test_a_damping_that_grows_with_the_amplitude_gives_a_smaller_amplitude():
    def growing(y):
        return DELTA * (1 + 20 * y / B)

    re = B * (B * N / ST) / 15e-6
    c_lat = hand_clat0(re)
    for method in ("method 1", "method 2"):
        bare = vortex.vortex_amplitude(method, DELTA, **COMMON)
        damped = vortex.vortex_amplitude(method, growing, **COMMON)
        assert damped.converged
        assert damped.amplitude < bare.amplitude
        assert damped.log_decrement == pytest.approx(growing(damped.amplitude), rel=1e-9)
        assert damped.scruton == pytest.approx(
            2 * damped.log_decrement * M_E / (RHO * B**2), rel=1e-9
        )

    # method 1's fixed point by hand: y = b K K_w c_lat / (St^2 Sc(delta(y)))
    def gap(y):
        sc = 2 * growing(y) * M_E / (RHO * B**2)
        return y - B * 0.13 * hand_kw(hand_lj(y / B), L / B) * c_lat / (ST**2 * sc)

    expected = brentq(gap, 1e-6, 1.0, xtol=1e-14)
    damped = vortex.vortex_amplitude("method 1", growing, **COMMON)
    assert damped.amplitude == pytest.approx(expected, rel=1e-7)


def test_the_smallest_fixed_point_is_returned():
    """A damping high over a band of amplitudes [0.02, 0.06] m and low elsewhere: the
    motion, growing from rest, is held at the band's lower edge; the larger fixed point
    of the low damping (0.136 m) is not reached."""

    def step(x):
        return 1 / (1 + math.exp(-x))

    def banded(y):
        u = math.log(y)
        return DELTA + 0.1 * step((u - math.log(0.02)) / 0.1) * step((math.log(0.06) - u) / 0.1)

    re = B * (B * N / ST) / 15e-6
    c_lat = hand_clat0(re)

    def gap(y):
        sc = 2 * banded(y) * M_E / (RHO * B**2)
        return y - B * 0.13 * hand_kw(hand_lj(y / B), L / B) * c_lat / (ST**2 * sc)

    assert gap(0.01) < 0 < gap(0.04)  # the first crossing lies in the band's lower edge
    assert gap(0.1) < 0 < gap(0.2)  # and a second one beyond it
    expected = brentq(gap, 0.01, 0.04, xtol=1e-14)
    result = vortex.vortex_amplitude("method 1", banded, **COMMON)
    assert result.converged
    assert result.amplitude == pytest.approx(expected, rel=1e-7)
    assert result.amplitude < 0.04


def test_method_two_with_a_large_decrement_gives_a_small_amplitude():
    """delta = 0.2: Sc = 80 > 4 pi K_a (about 7.7 at this Re), so c1 < 0 and only the
    c2 term is left: sigma / b about sqrt(c2 / (2 |c1|))."""
    big = 0.2
    re = B * (B * N / ST) / 15e-6
    sc = 2 * big * M_E / (RHO * B**2)
    expected, c1 = hand_method_two(B, L, ST, sc, M_E, hand_ka(re))
    assert c1 < 0
    number = vortex.vortex_amplitude("method 2", big, **COMMON)
    function = vortex.vortex_amplitude("method 2", lambda y: big, **COMMON)
    assert number.amplitude == pytest.approx(expected, rel=1e-6)
    assert function.amplitude == pytest.approx(expected, rel=1e-6)
    assert number.amplitude < 0.05 * B
    bare = vortex.vortex_amplitude("method 2", DELTA, **COMMON)
    assert number.amplitude < 0.1 * bare.amplitude


def test_an_amplitude_past_the_largest_known_is_not_converged():
    result = vortex.vortex_amplitude("method 1", lambda y: DELTA, largest=0.05, **COMMON)
    assert not result.converged
    assert result.amplitude == pytest.approx(0.05, rel=1e-9)
    assert "0.05" in result.message


def test_a_wind_below_lock_in_gives_no_amplitude_as_a_number():
    # v_crit / v_m = 6.67 / 5 > 1.25: c_lat = 0 (Table E.3)
    slow = COMMON | {"mean_speed_at_top": 5.0}
    assert vortex.vortex_amplitude("method 1", DELTA, **slow).amplitude == 0.0


def test_a_wind_below_lock_in_gives_no_amplitude_as_a_function():
    slow = COMMON | {"mean_speed_at_top": 5.0}
    result = vortex.vortex_amplitude("method 1", lambda y: DELTA, **slow)
    assert result.amplitude <= 1e-6 * B


# ------------------------------------------------------------- bad inputs


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: vortex.critical_speed(0.0, N, ST), "width"),
        (lambda: vortex.critical_speed(B, -1.0, ST), "frequency"),
        (lambda: vortex.critical_speed(B, N, 0.0), "strouhal"),
        (lambda: vortex.critical_speed("wide", N, ST), "width"),
        (lambda: vortex.scruton_number(-0.01, M_E, B), "log_decrement"),
        (lambda: vortex.scruton_number(DELTA, 0.0, B), "equivalent_mass"),
        (lambda: vortex.scruton_number(DELTA, M_E, B, air_density=0.0), "air_density"),
        (lambda: vortex.reynolds_number(B, 0.0), "speed"),
        (lambda: vortex.reynolds_number(B, 5.0, viscosity=-1.0), "viscosity"),
        (lambda: vortex.basic_lateral_coefficient(0.0), "reynolds"),
        (lambda: vortex.basic_lateral_coefficient(1e5, "hexagon"), "shape"),
        (lambda: vortex.lateral_coefficient(-0.1, 5.0, 10.0), "basic"),
        (lambda: vortex.lateral_coefficient(0.5, 5.0, 0.0), "mean_speed"),
        (lambda: vortex.correlation_length(-0.1), "amplitude_ratio"),
        (lambda: vortex.correlation_factor(0.0, 30.0), "length_ratio"),
        (lambda: vortex.correlation_factor(6.0, float("nan")), "slenderness"),
        (lambda: vortex.method_one(B, 0.0, ST, 4.8, 0.3), "height"),
        (lambda: vortex.method_one(B, L, ST, 0.0, 0.3), "scruton"),
        (lambda: vortex.method_one(B, L, ST, 4.8, -0.3), "lateral"),
        (lambda: vortex.method_two(B, L, ST, -1.0, M_E, 4e5), "scruton"),
        (lambda: vortex.method_two(B, L, ST, 4.8, M_E, 0.0), "reynolds"),
        (lambda: vortex.method_two(B, L, ST, 4.8, M_E, 4e5, "oval"), "shape"),
        (lambda: vortex.vortex_amplitude("method 3", DELTA, **COMMON), "method"),
        (lambda: vortex.vortex_amplitude("method 1", -0.01, **COMMON), "decrement"),
        (lambda: vortex.vortex_amplitude("method 1", DELTA, **COMMON | {"width": 0}), "width"),
        (
            lambda: vortex.vortex_amplitude("method 2", DELTA, **COMMON | {"frequency": -1}),
            "frequency",
        ),
        (
            lambda: vortex.vortex_amplitude("method 1", DELTA, **COMMON | {"equivalent_mass": 0}),
            "equivalent_mass",
        ),
        (
            lambda: vortex.vortex_amplitude("method 1", DELTA, **COMMON | {"shape": "x"}),
            "shape",
        ),
        (
            lambda: vortex.vortex_amplitude(
                "method 1", DELTA, **COMMON | {"mean_speed_at_top": 0.0}
            ),
            "mean_speed",
        ),
    ],
)
def test_bad_inputs_name_the_argument(call, name):
    with pytest.raises(ValueError, match=name):
        call()


@pytest.mark.parametrize("decrement", [None, "0.012", True])
def test_a_decrement_that_is_not_a_number_is_refused(decrement):
    with pytest.raises(ValueError, match="decrement"):
        vortex.vortex_amplitude("method 1", decrement, **COMMON)


@pytest.mark.parametrize("largest", [0.0, -1.0])
def test_a_bad_largest_is_refused(largest):
    with pytest.raises(ValueError, match="largest"):
        vortex.vortex_amplitude("method 1", lambda y: DELTA, largest=largest, **COMMON)
