"""``python -m skijump``: the ``skijump`` command (``skijump.entry``)."""

from skijump.entry import entry

entry()
