"""Where chunks of runs are flown: in this process, in local worker threads (the compiled engine, which releases
the interpreter lock) or processes (the numpy engine), or on a Dask cluster. Each executor maps one pure
function over run ranges and yields the results in range order, with a bounded number of chunks in flight (so
memory stays flat as N grows)."""

import multiprocessing
import os
import sys
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, ThreadPoolExecutor
from concurrent.futures import wait as wait_futures

from aircraft import InputError


class SchedulerError(InputError):
    """The Dask scheduler cannot be used (unreachable, or the extra is not installed)."""


def default_workers() -> int:
    return max(1, os.cpu_count() or 1)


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


def run_local(fun: Callable, ranges: Sequence, workers: int, threads: bool = False) -> Iterator:
    """In this process for one worker; otherwise a pool of local threads (``threads``: for work that releases
    the interpreter lock, as the compiled kernel does) or processes (fork on Linux)."""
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
    with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context(method)) as pool:
        yield from _ordered(fun, ranges, pool.submit,
                            lambda fs: wait_futures(fs, return_when=FIRST_COMPLETED).done, 2 * workers)


def connect(address: str, timeout_s: float = 5.0):
    """A Dask client for the scheduler at ``address``, or a SchedulerError saying why not."""
    try:
        from distributed import Client
    except ImportError:
        raise SchedulerError("`scheduler` needs the distributed extra: pip install 'skijump[distributed]'") from None
    try:
        return Client(address, timeout=timeout_s, set_as_default=False)
    except (OSError, TimeoutError) as exc:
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
