"""One vocabulary: every key a command writes is in aircraft/vocabulary.py and the README's table is that
table; every JSON echoes its inputs; no negative zero and no trailing spaces in what people read; the shipped
F-16 thrust table works out of the box and is what its source says."""

import json
import re
from pathlib import Path

import pytest

from aircraft import load_aircraft
from aircraft.vocabulary import TERMS, markdown_table
from tests.cli import run_in_process
from tests.keys import columns_not_in_vocabulary, keys_of, not_in_vocabulary

README = Path(__file__).resolve().parents[1] / "README.md"
F16 = ["--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi"]


def run(capsys, *argv):
    """A command in this process: its exit status, stdout and stderr."""
    done = run_in_process(*argv)
    return done.returncode, done.stdout, done.stderr


def test_readme_table_is_the_vocabulary():
    text = README.read_text(encoding="utf-8")
    block = re.search(r"<!-- vocabulary:[^\n]*-->\n(.*?)<!-- /vocabulary -->", text, re.S)
    assert block is not None, "README has no vocabulary block"
    assert block.group(1).strip() == markdown_table().strip(), "run: python -m aircraft.vocabulary"


SUFFIX_UNITS = (("_ft_lb", "ft lb"), ("_deg_s", "deg/s"), ("_per_s", "runs/s"), ("_kt", "kt"), ("_deg", "deg"),
                ("_ft", "ft"), ("_s", "s"), ("_lb", "lb"), ("_g", "g"))
"""A name's unit suffix and the unit it promises (the longest suffix first)."""
WORD_NOT_UNIT = {"earth_sphere_shift_rel_predicted_from_g"}  # "from g": the gravity, not a unit


def test_every_unit_suffix_matches_its_unit():
    for key, term in TERMS.items():
        if key in WORD_NOT_UNIT:
            continue
        unit = next((u for suffix, u in SUFFIX_UNITS if key.endswith(suffix)), None)
        if unit is not None:
            assert term.unit == unit, f"{key}: unit {term.unit!r}, its name says {unit}"


COMMANDS = {
    "qsolve": ["qsolve", *F16, "--json", "--csv", "{dir}/q.csv"],
    "qfamily": ["qfamily", "--aircraft", "F-16", "--law", "optimum-alpha", "--vary", "tw", "--values", "0.5", "0.7",
                "--json", "--csv", "{dir}/f.csv"],
    "simulate": ["simulate", *F16, "--v-exit-kt", "110", "--json", "--csv", "{dir}/s.csv"],
    "launch-speed q": ["launch-speed", *F16, "--method", "q", "--json"],
    "launch-speed time": ["launch-speed", *F16, "--method", "time", "--json"],
    "montecarlo": ["montecarlo", *F16, "--margin-kt", "3", "--runs", "300", "--seed", "1", "--thrust-error-sigma",
                   "0.03", "--workers", "1", "--json", "--quiet", "--out", "{dir}/mc.csv"],
    "qsolve stick-fixed best": ["qsolve", "--aircraft", "F-15", "--tw", "0.71", "--ramp", "15", "--law", "stick-fixed",
                                "--elevator-deg", "best", "--q-exit", "3", "--json", "--csv", "{dir}/p.csv"],
    "rollup": ["rollup", "--aircraft", "F-16", "--tw", "0.9", "--ramp", "12", "--radius-ft", "600", "--deck-run-ft",
               "500", "--json", "--csv", "{dir}/r.csv"],
    "rollup find deck run": ["rollup", "--aircraft", "F-16", "--tw", "0.9", "--ramp", "12", "--radius-ft", "600",
                             "--find-deck-run", "--json", "--csv", "{dir}/d.csv"],
    "optimal": ["optimal", "--aircraft", "F-16", "--ramp", "15", "--nodes", "30", "--json", "--csv", "{dir}/o.csv"],
    "margin": ["margin", *F16, "--p-fail", "0.2", "--runs", "60", "--thrust-error-sigma", "0.03", "--workers", "1",
               "--json", "--quiet", "--csv", "{dir}/m.csv"],
}


@pytest.mark.parametrize("name", list(COMMANDS))
def test_every_key_and_column_is_in_the_vocabulary(name, tmp_path, capsys):
    argv = [a.format(dir=tmp_path) for a in COMMANDS[name]]
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    doc = json.loads(out)
    assert "inputs" in doc, "every command's JSON echoes its inputs"
    assert doc["inputs"]["aircraft"] == argv[argv.index("--aircraft") + 1]
    assert not_in_vocabulary(doc) == [], f"{name}: keys not in aircraft/vocabulary.py"
    for csv in tmp_path.glob("*.csv"):
        assert columns_not_in_vocabulary(csv) == [], f"{csv.name}: columns not in the vocabulary"
        assert not re.search(r"(^|,)-0(\.0*)?(,|$)", csv.read_text(), re.M), f"{csv.name} has a negative zero"
    assert "v_launch_kt" not in keys_of(doc), "the launch speed says which method gave it (v_launch_kt_q, _sim)"


def test_inputs_echo_the_defaults_in_the_vocabulary_names(capsys):
    code, out, err = run(capsys, "simulate", *F16, "--v-exit-kt", "110", "--json")
    assert code == 0, err
    inputs = json.loads(out)["inputs"]
    assert inputs["ramp_deg"] == 15.0 and inputs["v_exit_kt"] == 110.0
    assert inputs["controller"] == "default" and inputs["dt_s"] == 0.02 and inputs["exit_height_ft"] == 60.0
    assert inputs["alpha_exit_deg"] == 0.0 and inputs["thrust_model"] == "constant"
    # what an unset option stands for: the aircraft file's weight, psi = the ramp angle for constant psi
    assert inputs["weight_lb"] == load_aircraft("F-16").weight_lb and inputs["psi_deg"] == 15.0
    code, out, err = run(capsys, "qfamily", "--aircraft", "F-16", "--law", "optimum-alpha", "--vary", "ramp",
                         "--values", "10", "15", "--json")
    inputs = json.loads(out)["inputs"]
    assert code == 0 and inputs["tw"] == load_aircraft("F-16").nominal_tw and inputs["weight_lb"] == 35000.0



@pytest.mark.parametrize("argv, want", [
    # a family over T/W at the default ramp: the ramp and the law's psi there, the members as numbers
    (["qfamily", "--aircraft", "F-16", "--law", "constant-psi", "--vary", "tw", "--values", "0.5", "0.6:0.7:0.1"],
     {"ramp_deg": 15.0, "psi_deg": 15.0, "values": [0.5, 0.6, 0.7], "tw": None}),
    # optimum alpha: alpha_max from the aircraft, alpha_trim = alpha_max when not given
    (["qsolve", *F16[:-1], "optimum-alpha"], {"alpha_max_deg": 15.0, "alpha_trim_deg": 15.0}),
    (["qsolve", *F16[:-1], "optimum-alpha", "--alpha-max", "14", "--alpha-trim", "12"],
     {"alpha_max_deg": 14.0, "alpha_trim_deg": 12.0}),
    (["qfamily", "--aircraft", "F-16", "--law", "optimum-alpha", "--vary", "tw", "--values", "0.5"],
     {"alpha_max_deg": 15.0, "alpha_trim_deg": 15.0, "ramp_deg": 15.0}),
    (["rollup", "--aircraft", "F-16", "--tw", "0.9", "--ramp", "12", "--radius-ft", "600", "--deck-run-ft", "500"],
     {"weight_lb": 35000.0}),
    (["montecarlo", *F16, "--margin-kt", "3", "--runs", "50", "--seed", "1", "--quiet"], {"workers": "cores"}),
])
def test_inputs_fill_what_the_command_used(argv, want, capsys):
    """The echo says what was flown, not null, wherever an option's default was used (the review's cases)."""
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err
    inputs = json.loads(out)["inputs"]
    for key, value in want.items():
        if value == "cores":  # local workers: one per core unless asked
            assert isinstance(inputs[key], int) and inputs[key] >= 1, inputs[key]
        else:
            assert inputs[key] == value, (key, inputs[key])


@pytest.mark.parametrize("argv", [
    ["qsolve", *F16], ["qfamily", "--aircraft", "F-16", "--law", "constant-psi", "--vary", "tw", "--values", "0.2",
                       "0.5", "0.7"],
    ["simulate", *F16, "--v-exit-kt", "106.26"], ["launch-speed", *F16, "--method", "q"],
])
def test_text_has_no_trailing_spaces_and_no_negative_zero(argv, capsys):
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    for line in out.splitlines():
        assert line == line.rstrip(), f"trailing spaces: {line!r}"
        assert not re.search(r"(?<![\w.])-0(\.0+)?(?![\d.e])", line), f"negative zero: {line!r}"


def test_thrust_table_ships_for_the_f16_and_changes_the_answer(capsys):
    ac = load_aircraft("F-16")
    assert ac.thrust_table is not None and "F100" in ac.sources["propulsion.thrust_table"]
    code, out, _ = run(capsys, "launch-speed", *F16, "--method", "time", "--thrust-model", "table", "--json")
    assert code == 0
    with_table = json.loads(out)["v_launch_kt_sim"]
    code, out, _ = run(capsys, "launch-speed", *F16, "--method", "time", "--json")
    constant = json.loads(out)["v_launch_kt_sim"]
    # The table is 1 at 110 kt and rises below it (ram drag falls): at ~106 kt the thrust is ~0.2 % above the
    # nominal, so the launch speed is a little lower ... but the fly-out accelerates past 110 kt where it is
    # below the nominal; the answer moves by well under 1 % either way.
    assert with_table != constant and abs(with_table / constant - 1) < 0.01


@pytest.mark.jsbsim
@pytest.mark.slow
def test_thrust_table_is_what_jsbsim_gives():
    """The shipped table against JSBSim's F100 measured again, independently of the file (3 speeds)."""
    from aircraft import kt_to_fps
    from validation.jsbsim.stock_f16 import StockRig, StockSetup, thrust_table
    from validation.provenance.f16_thrust_table import NOMINAL_THRUST_LB, REFERENCE_KT
    rig = StockRig(StockSetup(tw=NOMINAL_THRUST_LB / 35_000.0, ramp_rad=0.2))
    throttle, _ = rig.throttle_for(kt_to_fps(REFERENCE_KT), NOMINAL_THRUST_LB)
    measured = thrust_table(rig, throttle, REFERENCE_KT, [60.0, 150.0, 250.0])
    shipped = load_aircraft("F-16").thrust_table
    for v, ratio in zip(measured.airspeed_kt, measured.thrust_ratio, strict=True):
        assert shipped.ratio(v) == pytest.approx(ratio, abs=2e-5), f"{v} kt"


def test_every_option_says_what_it_is_and_its_default():
    """Every option of every command has a help text, and one with a default says it ("default ...")."""
    import argparse

    from skijump.cli import build_parser

    missing = []

    def walk(parser, name):
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for sub_name, sub in action.choices.items():
                    walk(sub, f"{name} {sub_name}")
            elif not isinstance(action, argparse._HelpAction | argparse._VersionAction):
                text = action.help or ""
                has_default = action.default not in (None, False) and not action.required
                if not text or (has_default and "default" not in text):
                    missing.append(f"{name} {'/'.join(action.option_strings) or action.dest}")

    walk(build_parser(), "skijump")
    assert not missing, missing


# The only table columns that show a quantity otherwise than the vocabulary's decimals for its unit, and why.
OWN_FORMAT = {
    ("FAMILY_COLUMNS", "ramp_deg"): "the value the family varies, shown as given (12, not 12.000)",
    ("ROLLUP_COLUMNS", "q_exit_deg_s"): "the vocabulary's 3 decimals with a sign: nose up or down at the exit",
}


def test_every_table_shows_a_quantity_with_the_vocabularys_decimals():
    """One format per quantity: every column of the command line's tables with a unit shows it as the vocabulary
    says (``aircraft.vocabulary.decimals``), apart from the few listed above with their reason."""
    import skijump.optimal_output
    import skijump.output
    from aircraft.vocabulary import decimals
    from skijump.tables import Column

    own = {}
    for module in (skijump.output, skijump.optimal_output):
        for name, value in vars(module).items():
            for column in value if isinstance(value, list) else [value]:
                if (isinstance(column, Column) and column.key in TERMS and TERMS[column.key].unit not in ("", "-")
                        and column.fmt not in (None, decimals(column.key))):
                    own[(name, column.key)] = column.fmt
    assert set(own) == set(OWN_FORMAT), own
