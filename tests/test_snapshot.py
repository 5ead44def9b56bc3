"""The behaviour snapshot: every number 51 commands print (qsolve and qfamily for both laws, the time-domain
launch speed for both controllers, simulate with both integrators, the JSBSim cross-check of the F-16, seeded
Monte Carlo studies and a margin) against what they printed when recorded (``tests/snapshots/redesign.json``,
by ``python -m tests.snapshots.cases``; its docstring says when and what changed on purpose).

A restructuring that moves no arithmetic reproduces them bit for bit on the machine that recorded them; the
test allows 1e-12 relative, and REL_OPTIMUM_ALPHA for the optimum-alpha law. That law's alpha is the argmax of
a flat maximum, found to about the square root of the machine epsilon, so the last-ulp differences between
machines' math libraries (the same code and library versions on an AMD EPYC without AVX-512, 2026-12-17) move
it within that and its results by up to 3e-11 relative in the Q domain, 2.4e-12 in the time-domain launch
speed and 1.8e-9 with DOP853 (whose step-size control follows the trajectory); every constant-psi record was
still bit-equal there. The JSBSim cross-check's record was re-recorded on that machine (tests/snapshots/cases.py
says why) while the others come from the first; JSBSim is a separate program whose math-library calls are the
machine's, so that record is held to REL_JSBSIM, a precaution (whether it moves between machines was not measured).
"""

import json

import pytest

from tests.snapshots.cases import SNAPSHOT, run_json, strip

RECORDS = json.loads(SNAPSHOT.read_text())
REL = 1e-12
REL_OPTIMUM_ALPHA = 1e-8
REL_JSBSIM = 1e-9


def differences(want, got, path="", rel=REL):
    """Where ``got`` differs from ``want``: keys, lengths, strings exactly, numbers beyond ``rel``."""
    if isinstance(want, dict):
        out = [f"{path}: keys differ {sorted(set(want) ^ set(got))}"] if set(want) != set(got) else []
        return out + [d for k in want.keys() & got.keys() for d in differences(want[k], got[k], f"{path}.{k}", rel)]
    if isinstance(want, list):
        if len(want) != len(got):
            return [f"{path}: {len(got)} items, not {len(want)}"]
        return [d for i, (a, b) in enumerate(zip(want, got, strict=True))
                for d in differences(a, b, f"{path}[{i}]", rel)]
    if isinstance(want, float) and isinstance(got, int | float) and not isinstance(got, bool):
        if want == got or abs(want - got) <= rel * max(abs(want), abs(got)):
            return []
        return [f"{path}: {got!r}, not {want!r}"]
    return [] if want == got else [f"{path}: {got!r}, not {want!r}"]


def tolerance(argv) -> float:
    """The relative bound of a record: REL_OPTIMUM_ALPHA for the optimum-alpha law, REL_JSBSIM for the JSBSim
    cross-check, REL otherwise."""
    if "optimum-alpha" in argv:
        return REL_OPTIMUM_ALPHA
    return REL_JSBSIM if argv[0] == "crosscheck" else REL


def test_differences_sees_a_change():
    assert differences({"a": [1.0, "x"]}, {"a": [1.0 + 1e-11, "x"]}) == [".a[0]: 1.00000000001, not 1.0"]
    assert differences({"a": 1.0}, {"a": 1.0 + 1e-13}) == []
    assert differences({"a": 1}, {"b": 1})
    assert differences({"a": 1.0}, {"a": 1.0 + 1e-9}, rel=REL_OPTIMUM_ALPHA) == []
    assert differences({"a": 1.0}, {"a": 1.0 + 1e-7}, rel=REL_OPTIMUM_ALPHA)
    assert tolerance(["qsolve", "--law", "optimum-alpha"]) == REL_OPTIMUM_ALPHA and tolerance(["qsolve"]) == REL
    assert tolerance(["crosscheck", "jsbsim", "--law", "constant-psi"]) == REL_JSBSIM


@pytest.mark.slow
@pytest.mark.parametrize("record", RECORDS, ids=[" ".join(a for a in r["argv"] if a != "--json") for r in RECORDS])
def test_output_unchanged(record):
    raw = run_json(record["argv"])
    got = strip(raw, record["argv"][0])
    assert differences(record["output"], got, rel=tolerance(record["argv"])) == []
    for row in raw.get("rows", [raw]):  # the key added after the recording restates recorded numbers
        if row.get("psi_launch_deg") is not None:
            assert row["psi_launch_deg"] == pytest.approx(row["ramp_deg"] + row["alpha_launch_deg"], abs=1e-9)
