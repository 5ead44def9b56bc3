"""Progress on stderr (never on stdout, off with --quiet) and the report's cache (read back only for the same
code, a damaged entry recomputed)."""

import json
import pickle
import sys

import pytest

from aircraft.progress import bar
from tests.cli import run_in_process
from validation.report import cache as report_cache
from validation.report.cache import SectionCache, code_digest

MC = ["montecarlo", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi", "--margin-kt",
      "3", "--runs", "2000", "--seed", "1", "--thrust-error-sigma", "0.03", "--workers", "1", "--chunk-runs", "200"]


run = run_in_process


def test_progress_away_from_a_terminal_is_whole_lines_on_stderr():
    r = run(*MC, "--json")
    assert r.returncode == 0, r.stderr
    json.loads(r.stdout)  # stdout is the JSON object alone
    lines = r.stderr.strip().splitlines()
    assert lines and all(line.startswith("Monte Carlo: ") for line in lines), r.stderr
    assert "\r" not in r.stderr
    assert "2,000/2,000 runs (100 %)" in lines[-1] or "2000/2000 runs (100 %)" in lines[-1]


def test_a_time_domain_launch_speed_search_shows_the_fly_outs_it_flies():
    """launch-speed --method time (a DOP853 search takes minutes): fly-outs flown on stderr, the search's and then
    the faster-exit check's, JSON alone on stdout; --quiet silences it."""
    argv = ["launch-speed", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi", "--method",
            "time", "--json"]
    r = run(*argv)
    assert r.returncode == 0, r.stderr
    found = json.loads(r.stdout)
    lines = r.stderr.strip().splitlines()
    search = [line for line in lines if line.startswith("launch-speed search: ")]
    check = lines[len(search):]
    assert search and lines[:len(search)] == search, r.stderr
    assert check and all(line.startswith("faster exits: ") for line in check), r.stderr
    assert f"{found['flyouts']} fly-outs" in search[-1], (search[-1], found["flyouts"])
    assert f"{found['faster_exits']['checked']}/{found['faster_exits']['checked']} fly-outs" in check[-1], check
    quiet = run(*argv, "--quiet")
    assert quiet.returncode == 0 and quiet.stderr == "" and json.loads(quiet.stdout) == found


def test_quiet_prints_no_progress():
    r = run(*MC, "--quiet")
    assert r.returncode == 0 and r.stderr == ""


def test_a_line_at_most_every_few_seconds(capsys, monkeypatch):
    monkeypatch.setattr(sys, "stderr", sys.stderr)
    with bar(1000, "work", "items") as b:
        for _ in range(1000):
            b.update(1)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and err[0].startswith("work: 0/1000 items") and "1000/1000 items (100 %)" in err[1]


def test_disabled_bar_writes_nothing(capsys):
    with bar(10, "work", "items", enabled=False) as b:
        b.update(10)
    assert capsys.readouterr().err == ""


def test_cache_reads_back_what_it_kept(tmp_path):
    cache = SectionCache.at(tmp_path)
    assert cache.get("time", True) is None
    cache.put("time", True, {"answer": 42.0})
    assert cache.get("time", True) == {"answer": 42.0}
    assert cache.get("time", False) is None  # the full grid is another entry
    assert SectionCache.at(None).get("time", True) is None
    assert not list(tmp_path.glob("*.part"))


def test_a_damaged_entry_is_recomputed_not_trusted(tmp_path):
    cache = SectionCache.at(tmp_path)
    cache.put("jsbsim", False, [1, 2, 3])
    (entry,) = tmp_path.glob("jsbsim-full-*.pickle")
    entry.write_bytes(pickle.dumps([1, 2, 3])[:-3])
    assert cache.get("jsbsim", False) is None


def test_the_key_changes_with_the_code(tmp_path, monkeypatch):
    pkg = tmp_path / "fakepkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("X = 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(report_cache, "PACKAGES", ("fakepkg",))
    before = code_digest()
    (pkg / "__init__.py").write_text("X = 2\n")
    assert code_digest() != before
    (pkg / "__init__.py").write_text("X = 1\n")
    assert code_digest() == before


def test_unwritable_cache_is_skipped(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    cache = SectionCache.at(blocker / "cache")
    cache.put("time", True, 1)  # no error: the report does not depend on its cache
    assert cache.get("time", True) is None



@pytest.mark.parametrize("command", [["report", "--quick"], ["demo"]])
@pytest.mark.parametrize("given", ["{file}", "{file}/cache", "/proc/skijump-cache"])
def test_a_cache_folder_asked_for_that_cannot_be_used_is_refused_at_once(tmp_path, command, given):
    """--cache-dir given by name but a file, under a file, or where no folder can be made (/proc): exit 2, one line
    naming --cache-dir, before any section is computed (no report folder, nothing printed)."""
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    done = run(*command, "--out", str(tmp_path / "rep"), "--cache-dir", given.format(file=blocker))
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert "--cache-dir" in done.stderr and "is not allowed" in done.stderr and done.stdout == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_a_cache_folder_asked_for_is_made_and_left_empty_of_probes(tmp_path):
    folder = report_cache.usable_cache_dir(tmp_path / "a" / "b")
    assert folder.is_dir() and list(folder.iterdir()) == []

@pytest.mark.slow
@pytest.mark.xdist_group("report")
def test_second_report_reads_its_sections_from_the_cache(quick_report):
    """A second quick report from the same code takes every section from the cache (none computed again), with
    the same checks. (How much faster that is belongs to a benchmark, not to an assert.) The first is the
    session's quick report, computed with an empty cache."""
    from validation.report.page import SECTIONS, compute_report
    first, cache_dir = quick_report
    second = compute_report(quick=True, workers=2, cache_dir=cache_dir)
    assert first.meta["cached"] == [] and sorted(second.meta["cached"]) == sorted(SECTIONS)
    assert [(c.key, c.value) for c in first.checks] == [(c.key, c.value) for c in second.checks]
    assert all(second.meta["section_seconds"][k] == 0.0 for k in second.meta["cached"])
