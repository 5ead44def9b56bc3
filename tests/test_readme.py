"""The README's Python example runs as written (in a scratch folder: it writes an aircraft file), and every command
line it shows prints what it shows."""

import contextlib
import io
import re
import shlex
from pathlib import Path

import pytest

from tests.cli import run_in_process

README = Path(__file__).resolve().parents[1] / "README.md"


def test_python_example_runs_as_written(tmp_path, monkeypatch):
    text = README.read_text(encoding="utf-8")
    section = text[text.index("## Python"):text.index("## Layout")]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert len(blocks) == 1
    monkeypatch.chdir(tmp_path)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(blocks[0], "README.md", "exec"), {})
    printed = out.getvalue()
    assert "launch" in printed and "p_fail" in printed and (tmp_path / "f16_stores.toml").is_file()


def _examples():
    """(command line, the lines the README shows it printing) for every ``$ skijump ...`` example: a command may
    run on over several lines ending in a backslash; a block may hold several commands."""
    out = []
    for block in re.findall(r"```\n(\$ skijump .*?)```", README.read_text(encoding="utf-8"), re.S):
        lines, i = block.splitlines(), 0
        while i < len(lines):
            command = lines[i][2:]
            while command.endswith("\\"):
                i += 1
                command = command[:-1] + " " + lines[i].strip()
            i += 1
            shown = []
            while i < len(lines) and not lines[i].startswith("$ "):
                shown.append(lines[i])
                i += 1
            out.append((command, shown))
    return out


def _pattern(shown: list[str]) -> re.Pattern:
    """What the README's lines allow: a line "..." stands for any lines (none too), "..." inside a line for any
    text there (a number that differs between machines, such as IPOPT's iteration count); every other character
    as shown."""
    parts = [r"(?:[^\n]*\n)*?" if line == "..." else
             ".*?".join(re.escape(piece) for piece in line.split("...")) + r"\n" for line in shown]
    return re.compile("".join(parts))


EXAMPLES = _examples()


@pytest.mark.parametrize("command, shown", EXAMPLES, ids=[command[:60] for command, _ in EXAMPLES])
def test_readme_example_prints_what_it_shows(command, shown):
    """Every command the README shows, run as written (in this process, kernels compiled): it prints what the
    README says it prints, so an example cannot drift from the code."""
    result = run_in_process(*shlex.split(command)[1:])
    assert result.returncode == 0, result.stderr
    printed = result.stdout if result.stdout.endswith("\n") else result.stdout + "\n"
    assert _pattern(shown).fullmatch(printed), "README shows:\n" + "\n".join(shown) + "\nprinted:\n" + printed
