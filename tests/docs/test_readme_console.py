"""The console blocks of the README and the docs against the real output of the commands.

Each ``$ routesearch ...`` line of a ```` ```console ```` block is run (in-process, in a temporary
directory, in order, so files one command writes are there for the next) and its output is
compared with the lines the README shows under it:

- a line ``...`` stands for any number of lines (the README abbreviates);
- a line ending in ``...`` must match the start of an output line;
- measured times (``0.009 s``, ``3.77 s``) and byte counts that depend on them are compared as
  "a number": they change from run to run.

Commands too slow or too large for a test run (a 437 MB listing, the whole report) are listed in
:data:`NOT_RUN` with the reason; everything else is run.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from routesearch.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
#: The pages whose console blocks are run: the README and every page of the documentation.
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]

#: Commands shown but not run here, and why (a prefix of the command line is enough).
NOT_RUN = {
    "routesearch enumerate --polytope 24-cell -o routes.jsonl": "writes 437 MB",
    "routesearch report": "builds the whole report (minutes); tests/study/test_report.py covers it",
    "routesearch audit": "the README shows no output for it; tests/study/test_audit.py covers it",
    "routesearch estimate --polytope 600-cell": "20,000 probes of the 600-cell (slow here)",
}

_TIME = re.compile(r"\d+(?:\.\d+)?(?:e[+-]?\d+)?\s?(?:s|ms|µs)\b")


def _blocks() -> list[list[tuple[str, list[str]]]]:
    text = "\n".join(p.read_text(encoding="utf-8") for p in PAGES)
    out = []
    for block in re.findall(r"```console\n(.*?)```", text, flags=re.S):
        cmds: list[tuple[str, list[str]]] = []
        for line in block.splitlines():
            if line.startswith("$ "):
                cmds.append((line[2:].split("  #")[0].split(" #")[0].strip(), []))
            elif cmds and line.strip():
                cmds[-1][1].append(line)
        out.append(cmds)
    return out


def _norm(line: str) -> str:
    return _TIME.sub("<time>", line.rstrip())


def _matches(expected: list[str], actual: list[str]) -> bool:
    """Expected lines against actual ones, with ``...`` lines and ``...`` line endings."""
    exp = [_norm(x) for x in expected]
    act = [_norm(x) for x in actual]

    def go(i: int, j: int) -> bool:
        if i == len(exp):
            return j == len(act)
        if exp[i] == "...":
            return any(go(i + 1, k) for k in range(j, len(act) + 1))
        if j == len(act):
            return False
        e, a = exp[i], act[j]
        ok = a.startswith(e[:-3].rstrip()) if e.endswith("...") else a == e
        return ok and go(i + 1, j + 1)

    return go(0, 0)


def test_readme_has_console_blocks():
    cmds = [c for block in _blocks() for c, _ in block]
    assert len(cmds) >= 8 and all(c.startswith("routesearch ") for c in cmds)


def test_matcher_is_strict_where_it_should_be():
    assert _matches(["a", "...", "d"], ["a", "b", "c", "d"])
    assert _matches(["time: 0.009 s"], ["time: 1.5 s"])
    assert _matches(["x = 1, ..."], ["x = 1, y = 2"])
    assert not _matches(["a", "b"], ["a", "b", "extra line"])
    assert not _matches(["b", "a"], ["a", "b"])  # order matters
    assert not _matches(["count: 4848"], ["count: 4849"])


def _example_files(d: Path) -> None:
    """The files the pages' examples read: ``poses.csv``, as the README says it was made."""
    import numpy as np
    from scipy.spatial.transform import Rotation

    q = Rotation.random(40, random_state=7).as_quat(scalar_first=True)
    np.savetxt(d / "poses.csv", q, delimiter=",", header="w,x,y,z", comments="")


@pytest.mark.parametrize("block", range(len(_blocks())))
def test_console_block_matches_real_output(block, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    _example_files(tmp_path)
    drift = []
    for cmd, expected in _blocks()[block]:
        if any(cmd.startswith(p) for p in NOT_RUN):
            continue
        code = main(shlex.split(cmd)[1:])
        out = capsys.readouterr().out
        if code not in (0, 1) or not _matches(expected, out.splitlines()):
            drift.append(f"$ {cmd}   (exit {code})\n" + "\n".join(expected) + "\n--- real:\n" + out)
    assert not drift, "README console blocks differ from the real output:\n\n" + "\n\n".join(drift)
