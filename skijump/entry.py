"""The ``skijump`` console script (pyproject ``[project.scripts]``; ``python -m skijump`` runs the same).

It installs the SIGINT and SIGTERM handling before anything heavy is imported: loading numpy, scipy, pandas,
numba and the project takes seconds, and a Ctrl-C in that time would otherwise end in a traceback from inside
an import (SIGTERM, in nothing at all). Until ``skijump.cli.main`` takes over, nothing has been computed or
reserved, so a signal ends the process at once with the command's own one line and status. Only the standard
library is imported here.
"""

import os
import signal
import sys

EARLY = {signal.SIGINT: ("interrupted", 130), signal.SIGTERM: ("terminated", 143)}
"""Signal -> (the word of the error line, the exit status 128 + signal): as ``skijump.cli.main`` reports them."""


def _stop_early(signum, frame):
    word, code = EARLY[signum]
    if "--json" in sys.argv[1:]:  # the JSON error object, as main prints it under --json
        os.write(sys.stdout.fileno(), b'{"error": "%s"}\n' % word.encode())
    os.write(sys.stderr.fileno(), b"skijump: error: %s\n" % word.encode())
    os._exit(code)  # nothing to clean up yet; the interpreter's exit handlers could wait on a half-done import


def install_early_handlers() -> None:
    """SIGINT and SIGTERM end the process with the command's one line and status (130, 143) until
    ``skijump.cli.main`` installs its own (which clean up outputs and workers first)."""
    for signum in EARLY:
        if signal.getsignal(signum) is not signal.SIG_IGN:  # a background job's ignored Ctrl-C stays ignored
            signal.signal(signum, _stop_early)


def entry() -> None:
    """The ``skijump`` command: the early signal handling, then ``skijump.cli.entry``."""
    install_early_handlers()
    from skijump import cli  # numpy, scipy, numba and the project: seconds, now interruptible

    cli.entry()


if __name__ == "__main__":
    entry()
