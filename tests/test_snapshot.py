"""The behaviour snapshot: every number 51 commands print (qsolve and qfamily for both laws, the time-domain
launch speed for both controllers, simulate with both integrators, the JSBSim cross-check of the F-16, seeded
Monte Carlo studies and a margin) against what they printed when recorded (``tests/snapshots/redesign.json``,
by ``python -m tests.snapshots.cases``; its docstring says when and what changed on purpose).

A restructuring that moves no arithmetic reproduces them bit for bit; the test allows 1e-12 relative.
"""

import json

import pytest

from tests.snapshots.cases import SNAPSHOT, run_json, strip

RECORDS = json.loads(SNAPSHOT.read_text())
REL = 1e-12


def differences(want, got, path=""):
    """Where ``got`` differs from ``want``: keys, lengths, strings exactly, numbers beyond REL."""
    if isinstance(want, dict):
        out = [f"{path}: keys differ {sorted(set(want) ^ set(got))}"] if set(want) != set(got) else []
        return out + [d for k in want.keys() & got.keys() for d in differences(want[k], got[k], f"{path}.{k}")]
    if isinstance(want, list):
        if len(want) != len(got):
            return [f"{path}: {len(got)} items, not {len(want)}"]
        return [d for i, (a, b) in enumerate(zip(want, got, strict=True)) for d in differences(a, b, f"{path}[{i}]")]
    if isinstance(want, float) and isinstance(got, int | float) and not isinstance(got, bool):
        if want == got or abs(want - got) <= REL * max(abs(want), abs(got)):
            return []
        return [f"{path}: {got!r}, not {want!r}"]
    return [] if want == got else [f"{path}: {got!r}, not {want!r}"]


def test_differences_sees_a_change():
    assert differences({"a": [1.0, "x"]}, {"a": [1.0 + 1e-11, "x"]}) == [".a[0]: 1.00000000001, not 1.0"]
    assert differences({"a": 1.0}, {"a": 1.0 + 1e-13}) == []
    assert differences({"a": 1}, {"b": 1})


@pytest.mark.slow
@pytest.mark.parametrize("record", RECORDS, ids=[" ".join(a for a in r["argv"] if a != "--json") for r in RECORDS])
def test_output_unchanged(record):
    raw = run_json(record["argv"])
    got = strip(raw, record["argv"][0])
    assert differences(record["output"], got) == []
    for row in raw.get("rows", [raw]):  # the key added after the recording restates recorded numbers
        if row.get("psi_launch_deg") is not None:
            assert row["psi_launch_deg"] == pytest.approx(row["ramp_deg"] + row["alpha_launch_deg"], abs=1e-9)
