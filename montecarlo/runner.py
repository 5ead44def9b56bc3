"""Fly a Monte Carlo study in chunks, locally or on Dask, stream the per-run table to a file and
summarise it: failure probability with its interval, outcomes, percentiles, sensitivity."""

import math
import time
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from aircraft import AtomicFile, InputError, OutputSet, write_frame_csv
from aircraft.constants import DEG, deg_out
from aircraft.defaults import ENGINE, ENGINE_CHUNK_RUNS, STUDY_CHUNK_RUNS
from aircraft.progress import bar as progress_bar
from sim import OUTCOMES, Outcome, fly_batch, resolve_engine

from .execute import check_chunk, check_scheduler, check_workers, connect, run_dask, run_local
from .stats import CI_METHOD, percentiles, sensitivity, wilson_interval
from .study import ERROR_NAMES, Study, draw, runs_of

COMPACT = ("run", *ERROR_NAMES, "failed", "outcome", "sink_ft", "min_theta_deg", "max_alpha_deg", "max_nz_g",
           "t_trim_s", "x_trim_ft", "saturation_s")
"""The columns kept in memory for the summary (the whole table goes to the output file)."""


def fly_range(study: Study, bounds: tuple[int, int], engine: str = ENGINE) -> pd.DataFrame:
    """Runs [start, stop) of a study: every sampled input and every outcome, one row per run, flown by
    ``engine`` ("compiled" or "numpy", in this thread).

    A run fails when it sinks more than the flyout's max_sink_ft, passes the stall alpha, or does
    not finish (timeout, divergence)."""
    start, stop = bounds
    inputs = draw(study, start, stop)
    met = fly_batch(study.flyout, runs_of(inputs), dt=study.dt_s, engine=engine)
    out = inputs.assign(
        outcome=pd.Categorical.from_codes(met.outcome, categories=OUTCOMES), failed=met.outcome != Outcome.FLYAWAY,
        sink_ft=met.sink_ft,
        drop_below_exit_ft=met.drop_below_exit_ft, min_theta_deg=met.min_theta_rad / DEG,
        max_alpha_deg=met.max_alpha_rad / DEG, max_nz_g=met.max_nz_g, t_trim_s=met.t_trim_s,
        x_trim_ft=met.x_trim_ft, t_end_s=met.t_end_s, saturation_s=met.saturation_s)
    return out


def chunk_ranges(runs: int, chunk: int) -> list[tuple[int, int]]:
    return [(a, min(runs, a + chunk)) for a in range(0, runs, chunk)]


class _Fly:
    """A picklable 'fly this range of this study' for worker threads or processes and Dask."""

    def __init__(self, study, engine=ENGINE):
        self.study, self.engine = study, engine

    def __call__(self, bounds):
        return fly_range(self.study, bounds, self.engine)


class _Writer:
    """Per-run rows streamed to Parquet or CSV in a temporary file of a unique name beside the target
    (aircraft.files.AtomicFile), renamed over it when complete: by ``commit`` here, or, when the caller
    reserved it in its own OutputSet, with the caller's other outputs."""

    def __init__(self, path: Path | None, outputs: OutputSet | None = None):
        self.path = None if path is None else Path(path)
        if self.path is not None and self.path.suffix not in (".parquet", ".csv"):
            raise InputError(f"`out` '{self.path}' is not allowed: the file must end in .parquet or .csv")
        self.own = outputs is None
        self.target = None
        if self.path is not None:
            self.target = AtomicFile(self.path, "out") if self.own else outputs.reserve(self.path, "out")
        self.parquet = None
        self.wrote_header = False

    def write(self, frame: pd.DataFrame):
        if self.target is None:
            return
        if self.path.suffix == ".parquet":
            import pyarrow as pa
            import pyarrow.parquet as pq
            table = pa.Table.from_pandas(frame, preserve_index=False)
            if self.parquet is None:
                self.parquet = pq.ParquetWriter(self.target.tmp, table.schema)
            self.parquet.write_table(table)
        else:
            write_frame_csv(frame, self.target.tmp, append=self.wrote_header)
            self.wrote_header = True

    def commit(self):
        if self.parquet is not None:
            self.parquet.close()
        if self.target is not None and self.own:
            self.target.commit()

    def abort(self):
        if self.parquet is not None:
            self.parquet.close()
        if self.target is not None and self.own:
            self.target.abort()


@dataclass(frozen=True)
class StudyResult:
    study: Study
    table: pd.DataFrame  # the compact columns for every run (all columns when keep_table)
    summary: dict


def run_study(study: Study, chunk_runs: int = STUDY_CHUNK_RUNS, workers: int | None = None,
              scheduler: str | None = None, out: Path | None = None, progress: bool = False, keep_table: bool = False,
              v_launch_kt_q: float | None = None, outputs: OutputSet | None = None,
              engine: str = ENGINE) -> StudyResult:
    """Fly every run of ``study`` and summarise. Identical runs whatever chunk_runs, workers or
    scheduler (each run's inputs depend only on the seed and its index).

    Parameters
    ----------
    study : Study
    chunk_runs : int
        Runs per unit of work.
    workers : int, optional
        Local workers (default: one per core): threads flying the compiled kernel side by side, or with the
        numpy engine worker processes; ignored with ``scheduler`` (Dask workers fly the same engine).
    scheduler : str, optional
        A Dask scheduler address (``tcp://host:8786``).
    out : Path, optional
        Stream every run (inputs and outcomes) to this .parquet or .csv file.
    outputs : OutputSet, optional
        Reserve ``out`` in the caller's set (committed with its other outputs) instead of committing it here.
    progress : bool
        Runs flown, rate and time left on stderr (aircraft.progress).
    keep_table : bool
        Keep every column of every run in memory (default: the columns the summary needs).
    v_launch_kt_q : float, optional
        The Q-domain launch speed, kt, for the margin in the summary.
    engine : {"compiled", "numpy"}
        The RK4 engine (``sim.resolve_engine``: the compiled kernel by default, numpy where numba is missing).

    Returns
    -------
    StudyResult
        ``summary``: failure probability with its Wilson 95 % interval, outcomes, percentiles (units in the
        names), sensitivity; ``table``: one row per run.
    """
    check_chunk(chunk_runs, ENGINE_CHUNK_RUNS * 64)
    workers = check_workers(workers)
    if scheduler is not None:
        check_scheduler(scheduler)
    ranges = chunk_ranges(study.runs, chunk_runs)
    engine = resolve_engine(engine)
    fun = _Fly(study, engine)
    writer = _Writer(out, outputs)  # the output path is checked before anything is flown
    client = None
    parts = []
    t0 = time.perf_counter()
    try:
        client = connect(scheduler) if scheduler else None
        results = (run_dask(fun, ranges, client) if client is not None
                   else run_local(fun, ranges, workers, threads=engine == "compiled"))
        with progress_bar(study.runs, "Monte Carlo", "runs", progress) as bar:
            for frame in results:  # in range order, as chunks complete (local workers or Dask)
                writer.write(frame)
                parts.append(frame if keep_table else frame[list(COMPACT)])
                bar.update(len(frame))
        writer.commit()
    except BaseException:
        writer.abort()
        raise
    finally:
        if client is not None:
            client.close()
    elapsed = time.perf_counter() - t0
    table = pd.concat(parts, ignore_index=True)
    where = {"scheduler": scheduler} if scheduler else {"workers": workers}
    return StudyResult(study, table, summarize(study, table, elapsed, v_launch_kt_q, {**where,
                                                                                   "chunk_runs": chunk_runs}))


def summarize(study: Study, table: pd.DataFrame, elapsed_s: float, v_launch_kt_q=None, extra=None) -> dict:
    n = len(table)
    failures = int(table["failed"].sum())
    lo, hi = wilson_interval(failures, n)
    fo = study.flyout
    sigmas = study.errors.sigmas()
    counts = table["outcome"].value_counts()
    return {
        "aircraft": fo.aircraft.name, "law": fo.law.name, "controller": fo.controller.name, "tw": study.tw,
        "ramp_deg": deg_out(fo.ramp_rad), "weight_lb": study.weight_lb,
        "altitude_ft": study.atmosphere.altitude_ft, "temp_offset_c": study.atmosphere.temp_offset_c,
        "v_exit_kt_nominal": study.v_exit_kt, "v_launch_kt_q": v_launch_kt_q,
        "margin_kt": None if v_launch_kt_q is None else study.v_exit_kt - v_launch_kt_q,
        "max_sink_ft": fo.max_sink_ft, "seed": study.seed, "runs": n, "failures": failures,
        "p_fail": failures / n, "ci_low": float(lo), "ci_high": float(hi), "ci_method": CI_METHOD,
        "outcomes": {name: int(counts.get(name, 0)) for name in OUTCOMES},
        "errors_1sigma": sigmas, "elapsed_s": elapsed_s, "runs_per_s": n / elapsed_s if elapsed_s > 0 else math.inf,
        "percentiles": percentiles(table), "sensitivity": sensitivity(table, sigmas), **(extra or {}),
    }
