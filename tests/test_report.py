"""The design basis's printable page (bva_lib.book.report): its numbers and units as read."""

import math

import pytest

from bva_lib.book.report import design_number, unit_text


@pytest.mark.parametrize(
    ("value", "written"),
    [
        (0.35323, "0.353"),  # three significant figures
        (0.5, "0.500"),  # trailing zeros kept
        (-0.001234, "-0.00123"),
        (100.0, "100"),  # no decimal point left hanging
        (999.4, "999"),
        (999.7, "1000"),  # rounds up to four digits: a whole number, not 1.00e+03
        (1234.5, "1230"),  # from 1,000 on: whole numbers
        (-9876.5, "-9880"),
        (9999.4, "10,000"),  # rounds up into the separated range
        (12345.0, "12,300"),  # from 10,000 on: thousands separated, still 3 figures
        (1530000.0, "1,530,000"),
        (math.nan, "–"),
        (math.inf, "–"),
    ],
)
def test_design_numbers_by_hand(value, written):
    assert design_number(value) == written


@pytest.mark.parametrize(
    ("unit", "read"), [("m/s^2", "m/s²"), ("m2", "m²"), ("m^2", "m²"), ("kg", "kg"), ("", "")]
)
def test_units_as_a_reader_reads_them(unit, read):
    assert unit_text(unit) == read
