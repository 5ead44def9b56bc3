"""Commands run as a user types them (``skijump ARGS``), in the test's own process: the same ``main``, exit
status, stdout and stderr, without an interpreter start and with the compiled kernels loaded once per test
process. What only a real process shows (signals, a killed parent, the ``python -m skijump.cli`` entry point)
is tested with subprocesses in tests/test_input.py."""

import contextlib
import io
from dataclasses import dataclass


@dataclass(frozen=True)
class Completed:
    """What a command left: as subprocess.CompletedProcess names it."""

    returncode: int
    stdout: str
    stderr: str


def run_in_process(*argv: str) -> Completed:
    """Run ``skijump ARGV`` in this process and return its exit status, stdout and stderr."""
    from skijump.cli import main
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(argv)) or 0
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else 1
    return Completed(code, out.getvalue(), err.getvalue())
