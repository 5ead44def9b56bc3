"""The cross-validation report on a reduced grid: the page, its tables, and marks computed from them."""

import re

import numpy as np
import pandas as pd
import pytest

from validation.report.page import DEFAULT_TOLERANCES, compute_report, write_report

pytestmark = [pytest.mark.slow, pytest.mark.jsbsim]


@pytest.fixture(scope="module")
def data():
    return compute_report(quick=True, workers=2)


def test_page_and_tables(data, tmp_path):
    res = write_report(data, tmp_path)
    page = res.html_path.read_text(encoding="utf-8")
    assert page.startswith("<!DOCTYPE html>") and page.rstrip().endswith("</html>")
    assert not re.search(r"""(src|href)=["'](https?:)?//""", page)  # self-contained: nothing fetched
    assert page.count("data:image/png;base64,") >= 5
    for section in ("Q domain against time domain", "Time domain against JSBSim", "own numbers against the solver",
                    "Stock JSBSim F-16", "Monte Carlo", "figures, from the Q-domain solver", "Versions", "numpy",
                    "scipy", "jsbsim"):
        assert section in page
    for path in res.csv_paths:
        assert len(pd.read_csv(path)) > 0, path.name
    assert res.passed, [r for r in res.rows if r["result"] != "pass"]


def test_marks_are_computed_from_the_numbers_on_the_page(data, tmp_path):
    res = write_report(data, tmp_path / "ok")
    grid = pd.read_csv(tmp_path / "ok" / "time_vs_q.csv")
    checks = pd.read_csv(tmp_path / "ok" / "checks.csv")
    ideal = checks[checks["check"].str.startswith("ideal controller vs Q domain")].iloc[0]
    assert ideal["value"] == pytest.approx(np.nanmax(np.abs(grid["gap_ideal"])), rel=1e-9)
    assert ideal["result"] == "pass" and ideal["tolerance"] == DEFAULT_TOLERANCES["ideal_vs_q"]
    # A tolerance tighter than what was measured turns that mark, and only that one, to FAIL.
    broken = write_report(data, tmp_path / "broken", tolerances={"ideal_vs_q": ideal["value"] / 10})
    rows = {r["check"]: r["result"] for r in broken.rows}
    assert rows[ideal["check"]] == "FAIL"
    assert sum(v == "FAIL" for v in rows.values()) == 1 and not broken.passed
    page = broken.html_path.read_text(encoding="utf-8")
    assert 'class="fail">FAIL' in page and f"{len(rows) - 1} of {len(rows)} checks pass" in page
    assert len(res.rows) == len(broken.rows)
