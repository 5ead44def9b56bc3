"""The report page in a real browser: headless Chromium at 1400 px, a screenshot, and what is clipped.

``python -m validation.report.browser_check [PAGE.html] [--width 1400]`` (default: a quick report written to
a temporary folder) loads the page in Chromium, runs a script in it that measures every element (which ones
reach past the page's width outside a scrolling box; which text is cut inside its box; how wide each figure
is shown), saves a full-page screenshot beside the page and prints what it found. It exits 1 when
something is clipped or a figure is shown narrower than 90 % of the text column, and keeps its last result in
``validation/results/browser_check.json``.

Chromium is Debian's ``chromium`` package (``apt-get install chromium``); the script says so when it is
missing. It is a check run by hand and kept with its result, not a test: CI machines have no browser.
"""

import argparse
import html
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

MEASURE = r"""
<script>
window.addEventListener('load', () => {
  const width = document.documentElement.clientWidth;
  const inScroll = el => el.closest('.scroll') !== null;
  const name = el => el.tagName.toLowerCase() + (el.id ? '#' + el.id : '') +
                     (el.className && typeof el.className === 'string' ? '.' + el.className.split(' ')[0] : '');
  const past = [], cut = [];
  for (const el of document.body.querySelectorAll('*')) {
    if (el.tagName === 'SCRIPT' || el.id === 'skijump-measure') continue;
    const r = el.getBoundingClientRect();
    if (r.width === 0 && r.height === 0) continue;
    if (r.right > width + 0.5 && !inScroll(el)) past.push(name(el) + ' right ' + Math.round(r.right));
    const style = getComputedStyle(el);
    const hides = ['hidden', 'clip'].includes(style.overflowX) || style.textOverflow === 'ellipsis';
    if (hides && el.scrollWidth > el.clientWidth + 1 && !el.classList.contains('scroll'))
      cut.push(name(el) + ': ' + el.textContent.slice(0, 60));
  }
  const column = document.body.clientWidth - parseFloat(getComputedStyle(document.body).paddingLeft)
                 - parseFloat(getComputedStyle(document.body).paddingRight);
  const figures = [...document.querySelectorAll('figure img')].map(img => ({
    caption: img.alt.slice(0, 80), shown_px: Math.round(img.getBoundingClientRect().width),
    natural_px: img.naturalWidth}));
  const scrolls = [...document.querySelectorAll('.scroll')].filter(d => d.scrollWidth > d.clientWidth + 1)
                   .map(d => (d.querySelector('caption') || d).textContent.slice(0, 60));
  const out = {viewport_px: width, text_column_px: Math.round(column), past_the_page: past, cut_text: cut,
               figures: figures, tables_that_scroll: scrolls,
               page_height_px: document.documentElement.scrollHeight};
  const pre = document.createElement('pre');
  pre.id = 'skijump-measure';
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
});
</script>
"""


def chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome", "chrome"):
        found = shutil.which(name)
        if found:
            return found
    raise SystemExit("browser_check: no Chromium found; install Debian's package: apt-get install chromium")


def _run(browser: str, args: list[str], timeout_s: float = 180.0) -> str:
    base = [browser, "--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
            "--virtual-time-budget=10000"]
    done = subprocess.run(base + args, capture_output=True, text=True, timeout=timeout_s)
    if done.returncode != 0:
        raise SystemExit(f"browser_check: Chromium failed ({done.returncode}): {done.stderr.strip()[-300:]}")
    return done.stdout


def measure(page: Path, width_px: int = 1400, screenshot: Path | None = None) -> dict:
    """Load ``page`` in headless Chromium at ``width_px``; the measurements (see the module docstring)."""
    browser = chromium()
    with tempfile.TemporaryDirectory() as tmp:
        probe = Path(tmp) / page.name
        text = page.read_text(encoding="utf-8")
        probe.write_text(text.replace("</body>", MEASURE + "</body>"), encoding="utf-8")
        dom = _run(browser, [f"--window-size={width_px},1000", "--dump-dom", probe.as_uri()])
        found = re.search(r'<pre id="skijump-measure">(.*?)</pre>', dom, re.S)
        if found is None:
            raise SystemExit("browser_check: the page's measuring script did not run")
        result = json.loads(html.unescape(found.group(1)))
        if screenshot is not None:
            height = min(int(result["page_height_px"]), 16000)
            _run(browser, [f"--window-size={width_px},{height}", f"--screenshot={screenshot}", page.as_uri()])
            result["screenshot"] = str(screenshot)
    narrow = [f for f in result["figures"] if f["shown_px"] < 0.9 * result["text_column_px"]]
    result["figures_narrower_than_the_column"] = narrow
    result["passed"] = not (result["past_the_page"] or result["cut_text"] or narrow)
    return result


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m validation.report.browser_check",
                                     description=__doc__.split("\n")[0])
    parser.add_argument("page", nargs="?", type=Path, help="an index.html (default: a quick report, written now)")
    parser.add_argument("--width", type=int, default=1400, help="window width, px (default 1400)")
    args = parser.parse_args(argv)
    chromium()
    with tempfile.TemporaryDirectory() as tmp:
        page = args.page
        if page is None:
            from .page import build_report
            page = build_report(Path(tmp) / "report", quick=True).html_path
        shot = page.parent / f"screenshot-{args.width}px.png"
        result = measure(page.resolve(), args.width, shot)
        summary = {k: result[k] for k in ("viewport_px", "text_column_px", "past_the_page", "cut_text",
                                          "tables_that_scroll", "figures_narrower_than_the_column", "passed")}
        summary["figures_shown_px"] = sorted({f["shown_px"] for f in result["figures"]})
        print(json.dumps(summary, indent=2))
        if args.page is not None:
            print(f"screenshot: {shot}")
    from .. import keep
    keep("browser_check", summary)
    return 0 if result["passed"] else 1


if __name__ == "__main__":
    sys.exit(main())
