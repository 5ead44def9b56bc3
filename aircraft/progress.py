"""Progress of long work on stderr, with tqdm: a live bar on a terminal, a plain line every few seconds
elsewhere (a log, CI), nothing when it is switched off. Never on stdout, so ``--json`` output stays clean.

Library functions take ``progress: bool`` and open their own bars with ``bar(...)``; the command line
switches it off with ``--quiet``.
"""

import sys
import time

from tqdm import tqdm

from .defaults import PROGRESS_LINE_EVERY_S


class _LineBar(tqdm):
    """tqdm for a stream that is not a terminal: one whole line per update, at most every few seconds,
    and a last line when the work ends (no carriage returns in a log)."""

    def __init__(self, *args, **kwargs):
        self._last_line = -float("inf")
        super().__init__(*args, **kwargs)

    def display(self, msg=None, pos=None):
        now = time.monotonic()
        if msg == "" or now - self._last_line < PROGRESS_LINE_EVERY_S:
            return True
        self._line(now)
        return True

    def _line(self, now):
        self._last_line, self._last_n = now, self.n
        self.fp.write(self.__str__() + "\n")
        self.fp.flush()

    def close(self):
        if self.disable:
            return
        if self.n != getattr(self, "_last_n", None):  # the last state, once
            self._line(time.monotonic())
        self.disable = True  # tqdm's own close would add a carriage return and an empty line


def bar(total: int | None, what: str, units: str, enabled: bool = True):
    """A progress bar for ``total`` items (runs, searches, sections ...), described by ``what``.

    Parameters
    ----------
    total : int or None
        Items to do (None: unknown, the bar counts without a time left).
    what : str
        What is being done, a few words ("Monte Carlo", "report").
    units : str
        What the items are, plural ("runs", "searches", "sections").
    enabled : bool
        False gives a bar that shows nothing (``--quiet``).

    Returns
    -------
    tqdm
        Use as a context manager; ``update(n)`` after each n items, ``set_postfix_str`` for the current step.
    """
    stream = sys.stderr
    terminal = enabled and hasattr(stream, "isatty") and stream.isatty()
    cls = tqdm if terminal else _LineBar
    if terminal:
        bar_format = TERMINAL_FORMAT if total else TERMINAL_FORMAT_COUNT
    else:
        bar_format = LINE_FORMAT if total else LINE_FORMAT_COUNT
    return cls(total=total, desc=what, unit=f" {units}", file=stream, disable=not enabled,
               dynamic_ncols=terminal, mininterval=0.2 if terminal else 0.0, leave=True, bar_format=bar_format)


# rates always as items per second (tqdm would switch to "s/ item" below one a second)
TERMINAL_FORMAT = ("{desc}: {percentage:3.0f}%|{bar}| {n_fmt}/{total_fmt}{unit} [{elapsed}<{remaining}, "
                   "{rate_noinv_fmt}{postfix}]")
TERMINAL_FORMAT_COUNT = "{desc}: {n_fmt}{unit} [{elapsed}, {rate_noinv_fmt}{postfix}]"
LINE_FORMAT = ("{desc}: {n_fmt}/{total_fmt}{unit} ({percentage:.0f} %), {elapsed} elapsed, {remaining} left, "
               "{rate_noinv_fmt}{postfix}")
LINE_FORMAT_COUNT = "{desc}: {n_fmt}{unit}, {elapsed} elapsed, {rate_noinv_fmt}{postfix}"
