"""The project's errors: one base, and one class per kind of failure a caller handles differently.

* :class:`InputError` (also a ``ValueError``): the input is wrong; the message says what is wrong and
  what is allowed. Parameter names appear in it between backquotes (```runs` 0 is not allowed``); the
  command line shows its own flag there instead (``--runs 0 is not allowed``).
* :class:`InfeasibleError`: the input is valid but the case has no answer (the message says why).
* :class:`RuntimeFailure`: something outside the input failed while computing (JSBSim, a worker, a file
  system); not the user's fault, and not an input error.

These live in the bottom package so that every layer raises the same classes.
"""


class SkijumpError(Exception):
    """Base of every error the project raises on purpose."""


class InputError(SkijumpError, ValueError):
    """An input outside what is allowed; the message names it and says what is allowed."""


class InfeasibleError(SkijumpError):
    """A valid case that has no answer: the message is the reason."""


class RuntimeFailure(SkijumpError, RuntimeError):
    """A failure while computing that is not the input's fault (an external program, a worker)."""
