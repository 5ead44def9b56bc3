"""The command lines whose JSON output is the behaviour snapshot (tests/test_snapshot.py).

Recorded with `python -m tests.snapshots.cases` and kept in ``redesign.json``: every number each
command printed, so that a restructuring of the code can be shown to change none of them.

History: recorded before the redesign (laws as objects, one monitor, one search), which reproduced it
bit for bit except the DOP853 trim crossing (1e-15). Re-recorded for the verdict changes that followed,
where 42 of the 51 stayed bit-equal (every qsolve, every time-domain launch speed and fly-out count, the
margin) and 9 changed as intended: the A-10 ramp family's 18 and 20 deg rows are feasible (the Q domain
through its turning point); the F-4 at 100 kt is an impact, not a flyaway; a sink no longer ends a run
(the F-16 with --max-sink-ft 3 flies on to completion, the Monte Carlo runs that sink fly on: their sink
and x_trim percentiles, and an impact count); completion holds for 1 s (the cross-check compares 1 s more
of the fly-out).

Issue 12 (one vocabulary) renamed keys and did not re-record: the recorded numbers were kept and their keys
renamed in the file (``v_launch_kt`` -> ``v_launch_kt_q`` in the Q domain and ``v_launch_kt_sim`` in the time
domain; ``q_launch_kt``, ``v_q_launch_kt`` -> ``v_launch_kt_q``; ``v_nominal_kt`` -> ``v_exit_kt_nominal``; a
family's list under ``rows``), so the test still shows every number unchanged. The keys it added are left out
of the comparison (``ADDED``): ``inputs`` (the command line echoed) and the margin's case description; and
issue 14's ``psi_launch_deg`` (the ramp angle plus the recorded alpha at launch). Later (2026-12-18) the height
a run lost was renamed ``max_sink_ft`` -> ``sink_ft`` (``simulate``'s output, the Monte Carlo percentiles), so
that ``max_sink_ft`` is the allowance everywhere (``simulate``'s ``sink_allowed_ft`` -> ``max_sink_ft``), again in
the file, the numbers kept.

Issue 14 (JSBSim flying the stick-fixed law) changed the JSBSim cross-check on purpose and its record alone was
re-recorded (2026-12-17): the generated model's pitch-damping term now uses this step's c/2V (JSBSim updated
``aero/ci2vel`` after the aerodynamics, a one-step lag: 5e-10 in the launch speed), the JSBSim searches start
from a +-0.2 % bracket and reuse their JSBSim instances (other points inside the last bracket, so the
interpolated speeds move within it: 3e-11 relative in the launch speed, 1e-4 in the step-convergence study's
observed orders). The other 50 records were not re-recorded.

The optimum-alpha law past its trim speed (eighth session, 2026-12-18) holds the trim point's pitch attitude
instead of alpha_trim at any theta (exits far above the launch speed zoomed and sank). Of the 51 records only the
optimum-alpha Monte Carlo's changed, and only in percentiles of what happens after the trim crossing: max alpha,
max load factor and effector saturation a little, and the upper percentiles of min theta (the fastest exits climb
less steeply: p95 3.38 deg, was 4.19); its run, failure and outcome counts and every launch speed are unchanged.
That record alone was re-recorded.

The ninth session (2026-12-18) added ``faster_exits`` to ``qsolve`` and ``launch-speed`` (exits faster than the
launch speed flown to check that they pass too): a key of its own, left out of the comparison like ``inputs``;
nothing recorded changed.
"""

import contextlib
import io
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
SNAPSHOT = HERE / "redesign.json"

# Keys that measure the machine, not the answer.
VOLATILE = {"elapsed_s", "runs_per_s", "model_path", "version", "workers", "out"}
# Keys added after the recording, which describe the inputs or restate a recorded number: ``inputs`` (issue 12)
# and ``psi_launch_deg`` (issue 14: ramp + alpha at launch, both recorded).
ADDED = {"inputs", "psi_launch_deg", "faster_exits"}
ADDED_TO_MARGIN = {"ramp_deg", "weight_lb", "altitude_ft", "temp_offset_c", "max_sink_ft", "errors_1sigma"}

NOMINAL_TW = {"F-4": "0.52", "A-10": "0.34", "F-15": "0.71", "F-16": "0.57"}
LAWS = ("constant-psi", "optimum-alpha")
MC_ERRORS = ["--thrust-error-sigma", "0.03", "--speed-error-sigma-kt", "3", "--weight-error-sigma", "0.02",
             "--temp-offset-sigma-c", "5"]


def commands() -> list[list[str]]:
    out = []
    for name, tw in NOMINAL_TW.items():
        for law in LAWS:
            for ramp in ("8", "12", "16"):
                out.append(["qsolve", "--aircraft", name, "--tw", tw, "--ramp", ramp, "--law", law, "--json"])
    out.append(["qfamily", "--aircraft", "A-10", "--law", "constant-psi", "--vary", "ramp", "--values", "6:20:2",
                "--json"])
    out.append(["qfamily", "--aircraft", "F-15", "--law", "optimum-alpha", "--vary", "tw", "--values", "0.6:2.0:0.2",
                "--json"])
    for name, tw in NOMINAL_TW.items():
        for law in LAWS:
            for controller in ("ideal", "default"):
                out.append(["launch-speed", "--aircraft", name, "--tw", tw, "--ramp", "15", "--law", law,
                            "--method", "time", "--controller", controller, "--json"])
    for law, v in (("constant-psi", "100"), ("optimum-alpha", "95")):
        for integrator in ("rk4", "dop853"):
            out.append(["simulate", "--aircraft", "F-4", "--tw", "0.6", "--ramp", "12", "--law", law, "--v-exit-kt", v,
                        "--integrator", integrator, "--json"])
    out.append(["simulate", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi",
                "--v-exit-kt", "100", "--max-sink-ft", "3", "--json"])
    out.append(["crosscheck", "jsbsim", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi",
                "--json"])
    out.append(["montecarlo", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi",
                "--margin-kt", "5", "--runs", "5000", "--seed", "3", *MC_ERRORS, "--workers", "1", "--quiet",
                "--json"])
    out.append(["montecarlo", "--aircraft", "F-15", "--tw", "0.71", "--ramp", "15", "--law", "optimum-alpha",
                "--margin-kt", "8", "--runs", "600", "--seed", "5", *MC_ERRORS, "--workers", "1", "--quiet", "--json"])
    out.append(["margin", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi",
                "--p-fail", "0.05", "--runs", "400", "--seed", "2", *MC_ERRORS, "--workers", "1", "--json"])
    return out


def run_json(argv: list[str]):
    """The command run in this process (as `skijump ARGV`): its JSON output."""
    from skijump.cli import main
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(argv)
    assert code in (0, None), (argv, code)
    return json.loads(buf.getvalue())


def strip(value, command: str = ""):
    """The output without what measures the machine and without the keys added after the recording."""
    if isinstance(value, dict):
        drop = VOLATILE | ADDED | (ADDED_TO_MARGIN if command == "margin" else set())
        return {k: strip(v) for k, v in value.items() if k not in drop}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def main():
    records = []
    for argv in commands():
        print(" ".join(argv), file=sys.stderr, flush=True)
        records.append({"argv": argv, "output": strip(run_json(argv), argv[0])})
    SNAPSHOT.write_text(json.dumps(records, indent=1) + "\n")
    print(f"{len(records)} commands kept in {SNAPSHOT}", file=sys.stderr)


if __name__ == "__main__":
    main()
