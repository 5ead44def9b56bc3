"""Where chunks of runs are flown: in this process, in local worker threads (the compiled engine, which releases
the interpreter lock) or processes (the numpy engine), or on a Dask cluster. Each executor maps one pure
function over run ranges and yields the results in range order, with a bounded number of chunks in flight (so
memory stays flat as N grows)."""

import ctypes
import multiprocessing
import os
import re
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, ThreadPoolExecutor
from concurrent.futures import wait as wait_futures

from aircraft import InputError, checks
from aircraft.defaults import WORKERS_PER_CORE_MAX


class SchedulerError(InputError):
    """The Dask scheduler cannot be used (unreachable, or the extra is not installed)."""


def cores() -> int:
    return max(1, os.cpu_count() or 1)


def default_workers() -> int:
    return cores()


def check_workers(workers: int | None, cluster: bool = True) -> int:
    """Local worker processes: default one per core, at most WORKERS_PER_CORE_MAX per core. ``cluster``: the
    caller can run on a Dask cluster instead (`scheduler`), which the message then offers for more."""
    if workers is None:
        return default_workers()
    most = WORKERS_PER_CORE_MAX * cores()
    more = "; for more processes, use a Dask cluster (`scheduler`)" if cluster else ""
    return checks.integer("workers", workers, 1, most, how_to_ask=f"this machine has {cores()} cores{more}")


def check_chunk(chunk_runs: int, most: int) -> int:
    return checks.integer("chunk_runs", chunk_runs, 1, most)


SCHEDULER_ADDRESS = re.compile(r"^(?:(?:tcp|tls|ucx|inproc)://)?[A-Za-z0-9_.\-\[\]:]+:\d{1,5}$")


def check_scheduler(address: str) -> str:
    """A Dask scheduler address: [tcp://]host:port (also tls://, ucx://, inproc://)."""
    if not isinstance(address, str) or not SCHEDULER_ADDRESS.match(address.strip()):
        raise SchedulerError(f"`scheduler` {address!r} is not allowed: it must be a Dask scheduler address such as "
                             "tcp://host:8786")
    return address.strip()


def _ordered(fun: Callable, ranges: Sequence, submit: Callable, wait_any: Callable, window: int) -> Iterator:
    """fun over ranges through submit(), yielded in order, at most ``window`` chunks held at once."""
    futures, done, nxt, out = {}, {}, 0, 0
    while out < len(ranges):
        while nxt < len(ranges) and len(futures) + len(done) < window:
            futures[submit(fun, ranges[nxt])] = nxt
            nxt += 1
        if out in done:
            yield done.pop(out)
            out += 1
            continue
        for f in wait_any(list(futures)):
            done[futures.pop(f)] = f.result()


PR_SET_PDEATHSIG = 1  # linux/prctl.h


def _die_with_parent(parent_pid: int) -> None:
    """In a worker: end when the parent ends, however it ends (SIGKILL included). Linux asks the kernel
    (prctl PR_SET_PDEATHSIG); elsewhere a watchdog thread polls the parent's pid."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles an interrupt and stops the workers
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        ctypes.CDLL(None).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):
        pass

    def watch():
        while os.getppid() == parent_pid:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()
    if os.getppid() != parent_pid:  # the parent ended before the kernel was asked
        os._exit(1)


def _stop(pool: ProcessPoolExecutor) -> None:
    """Stop a pool now: end the worker processes, then cancel what has not started.

    The workers go first and the pool's own shutdown runs in a thread that is waited for at most a few
    seconds: an interrupt (Ctrl-C raises wherever this thread is) can land inside ``pool.submit`` while it
    holds the pool's lock, and a shutdown here would then wait for that lock for ever."""
    for child in multiprocessing.active_children():
        child.terminate()
    for child in multiprocessing.active_children():
        child.join(timeout=5)
    closer = threading.Thread(target=pool.shutdown, kwargs={"wait": False, "cancel_futures": True}, daemon=True)
    closer.start()
    closer.join(timeout=5)


def run_local(fun: Callable, ranges: Sequence, workers: int, threads: bool = False) -> Iterator:
    """In this process for one worker; otherwise a pool of local threads (``threads``: for work that releases
    the interpreter lock, as the compiled kernel does) or of local processes (fork on Linux) that die with this
    one, and are stopped at once if the work is interrupted or fails."""
    if workers <= 1 or len(ranges) <= 1:
        for r in ranges:
            yield fun(r)
        return
    if threads:
        with ThreadPoolExecutor(max_workers=workers) as pool:
            yield from _ordered(fun, ranges, pool.submit,
                                lambda fs: wait_futures(fs, return_when=FIRST_COMPLETED).done, 2 * workers)
        return
    method = "fork" if sys.platform.startswith("linux") else "spawn"
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context(method),
                               initializer=_die_with_parent, initargs=(os.getpid(),))
    try:
        yield from _ordered(fun, ranges, pool.submit,
                            lambda fs: wait_futures(fs, return_when=FIRST_COMPLETED).done, 2 * workers)
    except BaseException:
        _stop(pool)
        raise
    pool.shutdown(wait=True)


def connect(address: str, timeout_s: float = 5.0):
    """A Dask client for the scheduler at ``address``, or a SchedulerError saying why not."""
    address = check_scheduler(address)
    try:
        from distributed import Client
    except ImportError:
        raise SchedulerError("`scheduler` needs the distributed extra: pip install 'skijump[distributed]'") from None
    try:
        return Client(address, timeout=timeout_s, set_as_default=False)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        raise SchedulerError(f"cannot reach the Dask scheduler at {address!r}: {exc}") from None


def run_dask(fun: Callable, ranges: Sequence, client) -> Iterator:
    """On a Dask cluster: the same function over the same ranges, hence the same results, yielded
    in order with at most two chunks per worker in flight."""
    from distributed import as_completed

    window = 2 * max(1, len(client.scheduler_info().get("workers", {})))
    index, done, nxt, out = {}, {}, 0, 0
    running = as_completed(loop=client.loop)  # not the default client: there is none (no global state)

    def top_up():
        nonlocal nxt
        while nxt < len(ranges) and len(index) + len(done) < window:
            f = client.submit(fun, ranges[nxt], pure=False)
            index[f] = nxt
            running.add(f)
            nxt += 1

    top_up()
    while out < len(ranges):
        if out in done:
            yield done.pop(out)
            out += 1
            top_up()
            continue
        f = next(running)
        done[index.pop(f)] = f.result()
        top_up()
