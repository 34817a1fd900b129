"""The paper's printed numbers and the table beside ours (bva_lib.book.paper)."""

import pytest

from bva_lib.book.tables import MarkdownTable


def lines(table):
    return str(table).splitlines()


def test_comparison_table_uses_the_helper():
    from bva_lib.book.paper import compare, comparison_table, glue_items

    comparisons = [compare("omega1", 1.1654005), compare("reduction", 3.66)]
    table = comparison_table(comparisons)
    assert isinstance(table, MarkdownTable)
    assert lines(table)[1] == "|---|---|---:|---:|---:|:---:|"
    assert lines(table)[2].startswith(
        "| fixed frequency $\\omega_1$ | Sec. V, (5.1) | 1.1654 rad/s |"
    )
    assert lines(table)[3].endswith("| **no** |")
    items = dict(glue_items(comparisons))
    assert items["paper_omega1"] == pytest.approx(1.1654005)
    assert items["paper_omega1_agrees"] == "yes" and items["paper_reduction_agrees"] == "no"
    assert items["paper_reduction_diff"] == pytest.approx((3.66 - 3.5) / 3.5)
    assert list(dict(glue_items(comparisons[:1], prefix="nonlinear"))) == [
        "nonlinear_omega1",
        "nonlinear_omega1_diff",
        "nonlinear_omega1_agrees",
    ]


@pytest.mark.parametrize(
    ("ours", "agrees"),
    [(1.16544, True), (1.16536, True), (1.1654, True), (1.16546, False), (1.16534, False)],
)
def test_agreeing_is_rounding_to_the_printed_decimals(ours, agrees):
    # omega1 is printed 1.1654, four decimals: ours agrees within half a unit of the fourth
    from bva_lib.book.paper import PAPER_VALUES, compare

    assert PAPER_VALUES["omega1"].decimals == 4 and PAPER_VALUES["omega1"].value == 1.1654
    comparison = compare("omega1", ours)
    assert comparison.agrees is agrees
    assert comparison.relative_difference == pytest.approx((ours - 1.1654) / 1.1654, rel=1e-12)


def test_an_unknown_paper_value_is_refused_with_the_known_ones():
    from bva_lib.book.paper import compare

    with pytest.raises(ValueError, match="unknown paper value 'omega3'; known: rbar_min_3rad"):
        compare("omega3", 1.0)
