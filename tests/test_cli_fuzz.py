"""Random input to ``bva`` and to the structure-file reader: an answer or one line, nothing else.

Whatever options a user types (numbers of any size or none, text, empty strings), ``bva``
either answers (exit status 0, finite numbers in its JSON, null only where the model says a
quantity does not exist) or refuses on one line ``bva: error: ...`` with exit status 2:
never a traceback, never another status. Whatever bytes a structure file holds,
:func:`bva_lib.design.structure.load_structure` returns or raises a ValueError naming the
file. The commands are kept cheap (``tune``, ``simulate --steady`` and ``sweep --n 3``),
so the file runs in well under a minute.
"""

import contextlib
import io
import json
import math
import re

from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

from bva_lib import Params
from bva_lib.cli import main
from bva_lib.design.structure import load_structure
from bva_lib.linear.optimal import METHODS
from bva_lib.system import inputs
from bva_lib.system.params import check_ranges

COMPILING = "bva: compiling the model's kernels"


def examples(full):
    """``full`` examples, scaled by the profile's ``max_examples`` against Hypothesis' 100.

    The default profile keeps ``full``; ``make test-fast`` loads the ``fast`` profile
    (``tests/conftest.py``), a fifth.
    """
    return max(1, round(full * settings.default.max_examples / 100))


# a little beyond the range of each key, so that values fall on both sides of its edges
SPANS = {
    "omega0": (0.0, 60.0),
    "frequency_hz": (0.0, 9.0),
    "nu": (0.0, 0.35),
    "n_x": (0.0, 0.5),
    "damping_ratio": (0.0, 0.25),
    "log_decrement": (0.0, 1.5),
    "f0": (0.0, 3.5),
    "f0_g": (0.0, 0.35),
    "force_n": (0.0, 1e6),
    "modal_mass_kg": (0.0, 1e7),
    "g": (9.6, 10.0),
    "omega0_y": (0.0, 60.0),
    "frequency_y_hz": (0.0, 9.0),
    "n_y": (0.0, 0.5),
    "damping_ratio_y": (0.0, 0.25),
    "log_decrement_y": (0.0, 1.5),
    "rbar": (0.0, 120.0),
    "n_eta": (0.0, 2.0),
}

STRUCTURES = [
    (),
    ("--omega0", "1.131", "--nu", "0.02", "--n-x", "0.009", "--f0-g", "0.002"),
    (
        "--frequency-hz",
        "0.5",
        "--nu",
        "0.08",
        "--damping-ratio",
        "0.02",
        "--force-n",
        "3e4",
        "--mass",
        "1e6",
    ),
    ("--omega0", "6", "--nu", "0.005", "--log-decrement", "0.05", "--f0", "0.01"),
    (
        "--omega0",
        "0.3",
        "--nu",
        "0.15",
        "--n-x",
        "0.015",
        "--f0-g",
        "0.08",
        "--rbar",
        "100",
        "--n-eta",
        "0.07",
    ),
]

ODD_TEXTS = [
    "",
    " ",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "1e309",
    "-1e309",
    "1e-320",
    "0",
    "-0",
    "0x10",
    "1_000",
    "1,3",
    " 1.3 ",
    "٣",
    "1e",
    "e1",
    "--",
    "-",
    "--json",
    "None",
    "null",
    "true",
    "minimax",
    "all",
    "1/0",
    "1j",
    "+1.",
    ".5",
]

number_texts = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.floats(min_value=-1e3, max_value=1e3).map(str),
    st.integers(min_value=-(10**40), max_value=10**40).map(str),
    st.sampled_from(ODD_TEXTS),
    st.text(max_size=10),
)


# the range of each key in its own unit, where most drawn values fall
IN_RANGE = {
    "omega0": (0.06, 50.0),
    "frequency_hz": (0.01, 7.9),
    "nu": (0.001, 0.3),
    "n_x": (0.0, 0.2),
    "damping_ratio": (0.0, 0.2),
    "log_decrement": (0.0, 1.28),
    "f0": (0.0, 2.9),
    "f0_g": (0.0, 0.3),
    "force_n": (0.0, 1e5),
    "modal_mass_kg": (1.0, 1e7),
    "g": (9.7, 9.9),
    "omega0_y": (0.06, 50.0),
    "frequency_y_hz": (0.01, 7.9),
    "n_y": (0.0, 0.2),
    "damping_ratio_y": (0.0, 0.2),
    "log_decrement_y": (0.0, 1.28),
    "rbar": (0.01, 200.0),
    "n_eta": (0.0, 2.0),
}
GROUP_OF = {key: keys for keys in inputs.GROUPS.values() for key in keys}


def value_for(key):
    """Text for the option of ``key``: mostly inside its range, often near it, or anything."""
    low, high = SPANS[key]
    near = st.floats(min_value=low - 0.1 * (high - low), max_value=high).map(repr)
    inside = st.floats(*IN_RANGE[key]).map(repr)
    return st.one_of(inside, inside, inside, near, number_texts)


tuning_texts = st.one_of(st.sampled_from(METHODS), st.sampled_from(ODD_TEXTS), st.text(max_size=8))


@st.composite
def structure_values(draw):
    """A structure by key: one of a few whole ones, some of its values changed or added."""
    values = dict(zip(*[iter(draw(st.sampled_from(STRUCTURES)))] * 2, strict=True))
    values = {key[2:].replace("-", "_"): text for key, text in values.items()}
    values = {"modal_mass_kg" if key == "mass" else key: text for key, text in values.items()}
    keys = draw(st.lists(st.sampled_from([*SPANS, "tuning", "absorber"]), max_size=4, unique=True))
    for key in keys:
        if key == "absorber":  # both of its values, or one alone
            for part in draw(st.sampled_from([("rbar", "n_eta"), ("rbar",), ("n_eta",)])):
                values[part] = draw(value_for(part))
            continue
        if draw(st.integers(0, 3)):  # mostly the quantity in another unit, not twice
            for other in GROUP_OF.get(key, ()):
                values.pop(other, None)
        values[key] = draw(tuning_texts if key == "tuning" else value_for(key))
    return values


@st.composite
def structure_options(draw):
    """A structure as options (:func:`structure_values`), or random options altogether."""
    if draw(st.integers(0, 4)):
        values = draw(structure_values())
    else:
        keys = draw(st.lists(st.sampled_from([*SPANS, "tuning"]), max_size=6, unique=True))
        values = {key: draw(number_texts) for key in keys}
    argv = []
    for key, text in values.items():
        argv += [inputs.option_name(key), text]
    return argv


def run(argv):
    """``bva argv`` in-process: (status, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(argv)
    return status, out.getvalue(), err.getvalue()


def nulls(value, path=""):
    """The paths of every null in a JSON document."""
    if value is None:
        return [path]
    if isinstance(value, dict):
        return [p for key, item in value.items() for p in nulls(item, f"{path}.{key}")]
    if isinstance(value, list):
        return [p for index, item in enumerate(value) for p in nulls(item, f"{path}[{index}]")]
    return []


def numbers(value):
    """Every number in a JSON document."""
    if isinstance(value, bool):
        return []
    if isinstance(value, int | float):
        return [value]
    if isinstance(value, dict):
        return [n for item in value.values() for n in numbers(item)]
    if isinstance(value, list):
        return [n for item in value for n in numbers(item)]
    return []


def allowed_nulls(document):
    """Where the model says a quantity does not exist, for this document."""
    allowed = {".params.omega0_y"}  # a carrier fixed in y
    if document["absorber"]["origin"] != "tuned":
        allowed.add(".absorber.tuning")  # the paper's or a given absorber
    if document["command"] == "simulate":
        allowed.add(".t_event")  # no event: the ball stayed inside the model's domain
        if document["detached"] or not document["converged"]:
            allowed |= {
                f".{key}" for key in ("x_amplitude", "eta_amplitude", "mu_max", "normal_min")
            }
    if document["command"] == "sweep":
        columns = (
            "x_amplitude",
            "eta_amplitude",
            "mu_max",
            "normal_min",
            "out_of_plane_multiplier",
        )
        for index, valid in enumerate(document["valid"]):
            if not valid:  # no periodic orbit inside the model's domain there
                allowed |= {f".{column}[{index}]" for column in columns}
    return allowed


def nearly_undamped(document):
    """Both the carrier and the given absorber damped by less than 1e-6 of critical."""
    p = document["params"]
    omega_abs = math.sqrt(p["g"] / (1.4 * p["rbar"]))
    return (
        document["absorber"]["origin"] == "given"
        and max(p["n_x"] / p["omega0"], p["n_eta"] / (1.4 * omega_abs)) < 1e-6
    )


def check_answer(argv, status, out, err):
    """The contract: a JSON answer with status 0, or one error line with status 2."""
    event(f"exit status {status}")  # shown by --hypothesis-show-statistics
    if status == 2:
        assert out == "", argv
        lines = err.splitlines()
        assert len(lines) == 1 and lines[0].startswith("bva: error: "), (argv, err)
        return None
    assert status == 0, (argv, status, err)
    assert all(line.startswith(COMPILING) for line in err.splitlines()), (argv, err)
    document = json.loads(out)
    assert all(math.isfinite(number) for number in numbers(document))
    unexpected = set(nulls(document)) - allowed_nulls(document)
    if unexpected == {".absorber.linear_peak"} and nearly_undamped(document):
        # a known library bug (test_structure.py::test_a_nearly_undamped_given_absorber_...):
        # the closed form cancels to nan or inf at the peak; left out until it is fixed
        assert re.search(r"(nan|inf) m, is (nan|inf) %", document["absorber"]["message"])
        event("known bug: a nearly undamped given absorber")
        assume(False)
    assert not unexpected, (argv, sorted(unexpected))
    # the system used is one a real structure can have
    params = {key: value for key, value in document["params"].items() if key != "units"}
    check_ranges(Params(**params))
    absorber = document["absorber"]
    assert absorber["origin"] in ("paper", "tuned", "given")
    assert (absorber["rbar"], absorber["n_eta"]) == (params["rbar"], params["n_eta"])
    return document


FUZZ = settings(max_examples=examples(400), deadline=None, database=None)


@FUZZ
@given(
    structure=structure_options(),
    method=st.one_of(st.none(), st.sampled_from([*METHODS, "all"]), st.text(max_size=6)),
    as_text=st.integers(0, 4),
)
def test_tune_answers_or_refuses_on_one_line(structure, method, as_text):
    argv = ["tune", *structure]
    if method is not None:
        argv += ["--method", method]
    if not as_text:  # the table instead of JSON, now and then
        status, out, err = run(argv)
        assert status in (0, 2), (argv, status, err)
        if status == 0:
            assert out.startswith("system: ") and "\nabsorber: The absorber is " in out
        else:
            assert out == "" and len(err.splitlines()) == 1 and err.startswith("bva: error: ")
        return
    argv.append("--json")
    document = check_answer(argv, *run(argv))
    if document is not None:
        assert document["results"] and all(row["peak"] >= 0 for row in document["results"])
        if not structure:
            assert document["absorber"]["origin"] == "paper"
        elif document["absorber"]["origin"] == "tuned":
            assert document["absorber"]["tuning"] in METHODS


@settings(max_examples=examples(60), deadline=None, database=None)
@given(
    structure=st.sampled_from(STRUCTURES),
    omega=st.one_of(st.floats(min_value=0.0, max_value=15.0).map(repr), number_texts),
)
def test_simulate_steady_answers_or_refuses_on_one_line(structure, omega):
    argv = ["simulate", "--steady", "--omega", omega, *structure, "--json"]
    document = check_answer(argv, *run(argv))
    if document is not None:
        assert document["omega"] == float(omega)


@settings(max_examples=examples(60), deadline=None, database=None)
@given(
    structure=st.sampled_from(STRUCTURES),
    n=st.one_of(st.sampled_from(["1", "2", "3"]), number_texts),
    band=st.lists(
        st.one_of(st.floats(min_value=0.0, max_value=15.0).map(repr), number_texts), max_size=2
    ),
)
def test_sweep_answers_or_refuses_on_one_line(structure, n, band):
    try:
        small = int(n) <= 3
    except ValueError:
        small = True  # refused before any work
    n = n if small else "3"  # a large n is refused too, but only after a large sweep's check
    argv = ["sweep", "--n", n, *structure, "--json"]
    for option, value in zip(("--omega-min", "--omega-max"), band, strict=False):
        argv += [option, value]
    document = check_answer(argv, *run(argv))
    if document is not None:
        assert len(document["omega"]) == int(n)


# ---------------------------------------------------------------------------- the file reader

KEY_TEXTS = st.one_of(
    st.sampled_from(list(inputs.KEYS)),
    st.sampled_from(["omgea0", "Nu", "n-x", "f0 g", "1", "null", "true", "? x", "'nu'", "[a]"]),
    st.text(max_size=8),
)
VALUE_TEXTS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.floats(min_value=0.0, max_value=1.0).map(repr),
    st.sampled_from(
        [
            "null",
            "~",
            "",
            "true",
            "no",
            '"0.1"',
            "'x'",
            "[0.1]",
            "[0.1",
            "{a: 1}",
            "&a 1",
            "*a",
            "!!float 1",
            "!!str 1",
            "!!python/name:os.system",
            "|\n  x",
            ">",
            "- 1",
            "1e-3",
            "0x1F",
            "0o17",
            "1:30",
            ".inf",
            "2001-01-01",
            "@",
            "%YAML 1.1",
            "minimax",
            "h2",
            "best",
            "\t1",
        ]
    ),
    st.text(max_size=8),
)


@st.composite
def yaml_like(draw):
    """Text that looks like a structure file: key-value lines, some broken, some odd."""
    if draw(st.integers(0, 3)):  # a structure, some values odd
        values = draw(structure_values())
        if values:
            odd = draw(st.lists(st.sampled_from(list(values)), max_size=2, unique=True))
            values |= {key: draw(VALUE_TEXTS) for key in odd}
        lines = [f"{key}: {text}\n" for key, text in values.items()]
    else:
        lines = []
    for key, value, indent in draw(
        st.lists(
            st.tuples(KEY_TEXTS, VALUE_TEXTS, st.sampled_from(["", "", "  ", "- "])), max_size=3
        )
    ):
        lines.append(f"{indent}{key}: {value}\n")
    if draw(st.integers(0, 4)) == 0:
        lines.append(draw(st.text(max_size=20)))
    return "".join(draw(st.permutations(lines)))


def check_read(path):
    """load_structure returns, or raises a ValueError naming the file; nothing else."""
    try:
        values, structure = load_structure(path)
    except ValueError as error:
        assert str(path) in str(error), str(error)
        event("refused")
        return
    event("read")
    assert isinstance(values, dict) and structure.origin in ("paper", "tuned", "given")
    check_ranges(structure.params)


FILES = settings(
    max_examples=examples(150),
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)


@FILES
@given(content=st.binary(max_size=400))
def test_random_bytes_are_read_or_refused_naming_the_file(tmp_path, content):
    path = tmp_path / "random.yaml"
    path.write_bytes(content)
    check_read(path)


@FILES
@given(text=yaml_like())
def test_yaml_like_text_is_read_or_refused_naming_the_file(tmp_path, text):
    path = tmp_path / "structure.yaml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    check_read(path)


@FILES
@given(text=yaml_like())
def test_a_bad_file_on_the_command_line_gives_one_line(tmp_path, text):
    path = tmp_path / "options.yaml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    argv = ["tune", "--params", str(path), "--json"]
    status, out, err = run(argv)
    check_answer(argv, status, out, err)
    if status == 2:  # the file is the only input: the line names it
        assert str(path) in err, err
