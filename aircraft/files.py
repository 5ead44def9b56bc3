"""Writing files so that a failure never leaves a partial file that looks finished; JSON-ready values.

Every file the project writes goes through :func:`write_atomic` (or :class:`AtomicFile` when it is
streamed): the content goes to a temporary file of a unique name in the target's folder, which is
renamed over the target only when complete (a device or a named pipe, which a rename would destroy, has the
complete bytes copied into it instead). A folder written as one thing (the report) is an
:class:`AtomicFolder`: written beside the target and swapped in whole. A command's outputs are one
:class:`OutputSet`, committed together at its end.
"""

import contextlib
import math
import os
import re
import shutil
import signal
import stat
import sys
import tempfile
from pathlib import Path

import numpy as np

from .errors import InputError, RuntimeFailure


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


class AtomicFile:
    """A temporary file beside ``path`` (unique name, from mkstemp) that becomes ``path`` on
    :meth:`commit` and disappears on :meth:`abort`; ``tmp`` is where to write meanwhile.

    The path is checked when the file is made, before any work: an empty path, a folder, a path under a
    file or one that cannot be written is an InputError naming ``parameter``. A symbolic link is written
    through (its target is replaced, the link stays). Two writers of the same path each have their own
    temporary: the last to commit wins, whole.

    An existing target that is not a regular file (a character or block device such as /dev/null or a
    terminal, a named pipe, a shell's ``>(...)``), or an open descriptor (/dev/stdout, whatever it is), is
    ``streamed``: it cannot be replaced by a rename without destroying it, so the temporary is made in the
    system's temporary folder and its bytes are copied into the target, opened for writing, on :meth:`commit`."""

    def __init__(self, path, parameter: str = "path"):
        if str(path).strip() == "":
            raise InputError(f"`{parameter}` '' is not allowed: give the path of a file")
        given = Path(path)
        self.parameter = parameter
        self.streamed = _is_special(given)
        if self.streamed:  # written through its own name: /dev/stdout resolves to a pipe that has no path
            if not os.access(given, os.W_OK):
                raise InputError(f"`{parameter}` '{given}' cannot be written (permission denied)")
            self.path, folder = given, None
        else:
            target = given.resolve() if given.is_symlink() else given
            self.path = target
            if target.is_dir():
                raise InputError(f"`{parameter}` '{given}' is a folder: give the path of a file")
            _checked_parent(given, target, parameter)
            folder = target.parent
        try:
            fd, tmp = tempfile.mkstemp(prefix=f".{self.path.name}.", suffix=".part", dir=folder)
        except OSError as exc:
            raise InputError(f"`{parameter}` '{given}' cannot be written ({exc.strerror})") from None
        os.close(fd)
        self.tmp = Path(tmp)

    def commit(self) -> None:
        if self.streamed:
            self._copy_in()
            return
        try:
            os.chmod(self.tmp, 0o666 & ~_umask())  # mkstemp makes it private; give it the usual mode of a new file
            os.replace(self.tmp, self.path)
        except FileNotFoundError:
            raise RuntimeFailure(f"the temporary file {self.tmp} disappeared before it could be renamed over "
                                 f"{self.path}: {self.path} was not written") from None

    def _copy_in(self) -> None:
        """The finished temporary's bytes into the device, pipe or descriptor (opening a pipe waits for its
        reader), appended (a descriptor that is a regular file keeps what the command printed into it first); a
        reader that went away is a BrokenPipeError (the command ends quietly, as for its stdout)."""
        sys.stdout.flush()  # what the command printed comes first when the target is its own stdout
        try:
            with open(self.tmp, "rb") as source, open(self.path, "ab") as sink:
                shutil.copyfileobj(source, sink)
        except BrokenPipeError:
            raise
        except OSError as exc:
            raise RuntimeFailure(f"{self.path} could not be written ({exc.strerror})") from None
        finally:
            self.tmp.unlink(missing_ok=True)

    def abort(self) -> None:
        self.tmp.unlink(missing_ok=True)


def _is_special(path: Path) -> bool:
    """Whether ``path`` is written into rather than replaced: an existing target (through symbolic links) that is
    neither a regular file nor a folder, or an open descriptor (/dev/stdout, /dev/fd/N, /proc/self/fd/N: a
    rename would replace the file the shell opened, losing what the command prints into it)."""
    try:
        mode = os.stat(path).st_mode
    except OSError:  # nothing there yet (or under a file: said where the path is checked)
        return False
    return not (stat.S_ISREG(mode) or stat.S_ISDIR(mode)) or _through_a_descriptor(path)


def _through_a_descriptor(path: Path) -> bool:
    """Whether ``path``'s chain of symbolic links passes through a process's descriptor folder /proc/PID/fd."""
    for _ in range(40):  # the kernel's own limit on a chain of links
        if re.fullmatch(r"/proc/[^/]+/fd", os.path.realpath(path.parent)):
            return True
        if not path.is_symlink():
            return False
        path = path.parent / os.readlink(path)
    return False


def same_file(a, b) -> bool:
    """Whether two paths name one file: the same file on disk (through symbolic links and hard links), or,
    where either does not exist yet, the same path once resolved."""
    try:
        return os.path.samefile(a, b)
    except OSError:
        return Path(a).resolve() == Path(b).resolve()


def _checked_parent(given: Path, target: Path, parameter: str) -> None:
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        raise InputError(f"`{parameter}` '{given}' is under a file, not a folder") from None
    except OSError as exc:
        raise InputError(f"`{parameter}` '{given}': its folder cannot be made ({exc.strerror})") from None


class AtomicFolder:
    """A folder written as one thing: filled in a temporary folder beside ``path`` (``tmp``) and swapped in
    whole on :meth:`commit` (the previous one stays whole until then); :meth:`abort` removes the temporary.

    The folder it replaces must be empty or one that an AtomicFolder wrote: it lists its files in
    ``.skijump-files``, and a folder holding anything else is refused (an InputError naming ``parameter``),
    so that no file of the user's is ever removed. A symbolic link is written through."""

    MANIFEST = ".skijump-files"
    streamed = False  # always renamed into place (see AtomicFile)

    def __init__(self, path, parameter: str = "path", earlier=None):
        """``earlier``: a test ``folder -> bool`` for a folder an earlier version wrote without a list of its
        files (also replaced)."""
        self.earlier = earlier
        if str(path).strip() == "":
            raise InputError(f"`{parameter}` '' is not allowed: give the path of a folder")
        given = Path(path)
        target = given.resolve() if given.is_symlink() else given
        self.path, self.parameter = target, parameter
        # one stat, not exists() then is_dir(): another writer may move the folder away between the two
        try:
            is_folder = stat.S_ISDIR(os.stat(target).st_mode)
        except (FileNotFoundError, NotADirectoryError):  # nothing there, or a path under a file (said below)
            is_folder = None
        if is_folder is False:
            raise InputError(f"`{parameter}` '{given}' is a file: give the path of a folder")
        if is_folder:
            self._check_replaceable(given)
        _checked_parent(given, target, parameter)
        try:
            self.tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".part", dir=target.parent))
        except OSError as exc:
            raise InputError(f"`{parameter}` '{given}' cannot be written ({exc.strerror})") from None

    def _check_replaceable(self, given: Path) -> None:
        names, listed = set(), None
        for _ in range(20):  # another writer may swap the folder while it is read: read it again
            try:
                before = os.stat(self.path).st_ino
                names = {p.name for p in self.path.iterdir()}
                manifest = self.path / self.MANIFEST
                listed = set(manifest.read_text(encoding="utf-8").split("\n")) if manifest.is_file() else None
                if os.stat(self.path).st_ino == before:
                    break
            except FileNotFoundError:
                if not self.path.exists():
                    return  # gone: nothing to replace
        if not names or (self.earlier is not None and self.earlier(self.path)):
            return
        others = sorted(names - (listed or set()) - {self.MANIFEST})
        if listed is None or others:
            shown = ", ".join(others[:3]) + (", ..." if len(others) > 3 else "")
            raise InputError(f"`{self.parameter}` '{given}' holds files skijump did not write ({shown}): give a new "
                             "or empty folder, or one skijump wrote (it is replaced whole)")

    def commit(self) -> None:
        if not self.tmp.is_dir():
            raise RuntimeFailure(f"the temporary folder {self.tmp} disappeared before it could be renamed to "
                                 f"{self.path}: {self.path} was not written")
        names = sorted(p.name for p in self.tmp.iterdir())
        (self.tmp / self.MANIFEST).write_text("\n".join(names) + "\n", encoding="utf-8")
        os.chmod(self.tmp, 0o777 & ~_umask())  # mkdtemp makes it private
        old = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", suffix=".old", dir=self.path.parent))
        try:
            for attempt in range(100):  # another writer may put its folder in place between our two renames
                try:  # the other writer may also move it away between the test and the rename: then go on
                    if self.path.exists():
                        os.rename(self.path, old / f"previous{attempt}")
                except FileNotFoundError:
                    pass
                try:
                    os.rename(self.tmp, self.path)
                    return
                except OSError:
                    if not self.path.exists():
                        raise
            raise RuntimeFailure(f"{self.path} kept being replaced by another writer: it was not written")
        finally:
            shutil.rmtree(old, ignore_errors=True)

    def abort(self) -> None:
        shutil.rmtree(self.tmp, ignore_errors=True)


class OutputSet:
    """Every file one command writes, committed together. ``reserve`` checks a path and makes its temporary
    (before the work: a bad path fails before anything is computed); the command writes into ``.tmp``;
    ``commit`` renames them all into place at the end. On any failure (``abort``, or leaving the ``with``
    block by an exception, an interrupt included) no file is written and no temporary is left.

    ``read`` names the command's input files: an output that is one of them, or that is another output of
    the set (through symbolic links too), is an InputError when it is reserved."""

    def __init__(self):
        self.files: list[AtomicFile | AtomicFolder] = []
        self.inputs: list[tuple[Path, str]] = []

    def read(self, path, parameter: str, what: str | None = None) -> None:
        """``path`` is an input of the command, given to ``parameter``; ``what`` says what it is when it is not
        that parameter's own file (default: "the file given to `parameter`")."""
        what = what or f"the file given to `{parameter}`"
        for f in self.files:
            if same_file(f.path, path):
                raise _replaces_an_input(f.parameter, f.path, what)
        self.inputs.append((Path(path), what))

    def _check_new(self, path, parameter: str) -> None:
        for given, what in self.inputs:
            if same_file(given, path):
                raise _replaces_an_input(parameter, path, what)
        for f in self.files:
            if same_file(f.path, path):
                raise InputError(f"`{parameter}` '{path}' is not allowed: it is the file given to `{f.parameter}` "
                                 "too: give each output its own path")

    def reserve(self, path, parameter: str = "path") -> AtomicFile:
        self._check_new(path, parameter)
        f = AtomicFile(path, parameter)
        self.files.append(f)
        return f

    def reserve_folder(self, path, parameter: str = "path", earlier=None) -> AtomicFolder:
        self._check_new(path, parameter)
        f = AtomicFolder(path, parameter, earlier)
        self.files.append(f)
        return f

    def commit(self) -> None:
        # devices and pipes first, interruptible (opening a pipe waits for its reader; they cannot be taken
        # back, and a failure there leaves the renamed files unwritten)
        try:
            for f in [f for f in self.files if f.streamed]:
                f.commit()
                self.files.remove(f)
        except BaseException:
            self.abort()
            raise
        # the renames are not interrupted half-way: SIGINT and SIGTERM wait until they are done
        blocked = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
        try:
            while self.files:
                self.files[0].commit()
                self.files.pop(0)
        except BaseException:
            self.abort()
            raise
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, blocked)

    def abort(self) -> None:
        for f in self.files:
            f.abort()
        self.files = []

    def __enter__(self) -> "OutputSet":
        return self

    def __exit__(self, kind, value, traceback) -> None:
        if kind is None:
            self.commit()
        else:
            self.abort()


def _replaces_an_input(parameter: str, path, what: str) -> InputError:
    return InputError(f"`{parameter}` '{path}' is not allowed: it is {what}, an input of the command: give the "
                      "output another path")


@contextlib.contextmanager
def output_set(outputs: "OutputSet | None" = None):
    """The caller's OutputSet (the caller commits it), or a new one committed when the block ends."""
    if outputs is not None:
        yield outputs
        return
    with OutputSet() as own:
        yield own


def write_atomic(path, write) -> None:
    """Call ``write(tmp_path)`` on a temporary file in the same folder, then rename it into place."""
    target = AtomicFile(path)
    try:
        write(target.tmp)
        target.commit()
    except BaseException:
        target.abort()
        raise


def write_text_atomic(path, text: str) -> None:
    """``text`` (UTF-8) to ``path``, atomically."""
    write_atomic(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))


CSV_FLOAT_FORMAT = "%.10g"
"""Every CSV the project writes: ten significant digits."""


def write_frame_csv(frame, path, append: bool = False) -> None:
    """A pandas table as CSV into ``path`` (a temporary reserved by the caller): ten significant digits, no
    negative zero (-0.0 + 0.0 is 0.0), a header unless ``append``."""
    floats = frame.select_dtypes("float").columns
    if len(floats):
        frame = frame.assign(**{c: frame[c] + 0.0 for c in floats})
    frame.to_csv(path, mode="a" if append else "w", header=not append, index=False, float_format=CSV_FLOAT_FORMAT)


def write_csv_atomic(frame, path) -> None:
    """A pandas table as CSV (see ``write_frame_csv``), atomically."""
    write_atomic(path, lambda tmp: write_frame_csv(frame, tmp))


def jsonable(obj):
    """numpy scalars to Python, NaN and inf to None (JSON has neither), -0.0 to 0.0, through dicts and lists."""
    if isinstance(obj, dict):
        return {k: jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float):
        return obj + 0.0 if math.isfinite(obj) else None
    return obj
