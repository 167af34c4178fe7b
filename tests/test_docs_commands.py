"""Every ``robocell`` command in README.md and docs/*.md is run, and the figures the docs
state next to it are checked against the tool's output (issue 14).

How it works
------------
:func:`doc_blocks` reads the fenced code blocks of README.md and docs/*.md and keeps those
that run ``robocell`` (shell blocks; ``python``/``yaml`` listings are code, not commands).
A block's commands are its lines (``\\`` continuations joined, a leading ``$ `` prompt
dropped); in a block with ``$ `` prompts the other lines are the output the doc shows.

:data:`SPECS` says, for every such block (keyed by its file and first ``robocell``
command), how the test runs it: the block as written, or a stated reduced equivalent (with
the reason), or not at all (with the reason).  ``test_every_doc_command_has_a_spec`` fails
when a doc gains a command without a spec or loses one that has a spec, so no command goes
unrun silently.

Each block runs in bash (``set -e``) in a temporary directory that holds copies of the
repository's ``cells/``, ``examples/`` and ``benchmarks/`` and an empty ``docs/``, with a
``robocell`` on ``PATH`` that runs this checkout (``python -m robocell_cli``); the shared
data directory is linked as ``../shared`` when it exists.  Nothing is written into the
repository (checked).  Long blocks are marked slow; the slow set of this file took 3 min 21 s on the
shared 2-core machine (load average 4-5, 2026-12-21).

Tolerances: a figure shown with k decimals must equal the tool's value rounded to k
decimals (half a unit of the last digit shown, plus 1e-9 for binary rounding).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from tests.conftest import ROOT, SHARED_DATA, shared_data_skip_reason

DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
COPIED = ("cells", "examples", "benchmarks")
"""Repository directories the commands read (copied into the run directory)."""
TIMEOUT_S = 900


# ----------------------------------------------------------------------------- parsing


@dataclass(frozen=True)
class Block:
    """A fenced code block that runs ``robocell``."""

    doc: str
    """File name relative to the repository (``README.md``, ``docs/experiments.md``)."""
    commands: tuple[str, ...]
    """Its command lines (continuations joined, prompts dropped)."""
    output: tuple[str, ...]
    """The output it shows (lines of a block with ``$ `` prompts that are not commands)."""

    @property
    def key(self) -> tuple[str, str]:
        """(doc, first robocell command): what :data:`SPECS` is keyed by."""
        first = next(c for c in self.commands if _runs_robocell(c))
        return (self.doc, first)

    @property
    def script(self) -> str:
        return "\n".join(self.commands)


ROBOCELL = re.compile(r"(^|[\s;&|(])robocell\s")
FENCE = re.compile(r"^ {0,3}```(\w*)\s*$")


def _runs_robocell(line: str) -> bool:
    return bool(ROBOCELL.search(line))


def _strip_comment(line: str) -> str:
    """A shell line without its trailing ``# comment`` (outside quotes)."""
    quote = ""
    for i, ch in enumerate(line):
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (i == 0 or line[i - 1].isspace()):
            return line[:i].rstrip()
    return line.rstrip()


def doc_blocks(path: Path) -> list[Block]:
    """The blocks of ``path`` that run ``robocell`` (see the module docstring)."""
    blocks: list[Block] = []
    lines = path.read_text(encoding="utf-8").splitlines()
    i = 0
    while i < len(lines):
        start = FENCE.match(lines[i])
        if not start:
            i += 1
            continue
        language = start.group(1)
        body: list[str] = []
        i += 1
        while i < len(lines) and not FENCE.match(lines[i]):
            body.append(lines[i])
            i += 1
        i += 1
        if language not in ("", "sh", "bash", "console", "shell"):
            continue
        prompted = any(line.startswith("$ ") for line in body)
        commands: list[str] = []
        output: list[str] = []
        pending = ""
        for line in body:
            if prompted and not line.startswith("$ ") and not pending:
                output.append(line)
                continue
            text = line[2:] if line.startswith("$ ") else line
            text = pending + text.strip()
            if text.endswith("\\"):
                pending = text[:-1].rstrip() + " "
                continue
            pending = ""
            text = _strip_comment(text)
            if text:
                commands.append(text)
        if any(_runs_robocell(c) for c in commands):
            doc = str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else path.name
            blocks.append(Block(doc, tuple(commands), tuple(output)))
    return blocks


def all_blocks() -> list[Block]:
    return [b for doc in DOCS for b in doc_blocks(doc)]


def markdown_table(text: str, after: str) -> list[dict[str, str]]:
    """The rows of the first Markdown table after the first line of ``text`` that
    contains ``after``."""
    lines = text.splitlines()
    at = next(n for n, line in enumerate(lines) if after in line)
    rows = []
    header: list[str] | None = None
    for line in lines[at + 1 :]:
        if not line.startswith("|"):
            if header is not None:
                break
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if header is None:
            header = cells
        elif not set("".join(cells)) <= set("-: "):
            rows.append(dict(zip(header, cells, strict=True)))
    return rows


def shown(text: str, value: float | None) -> bool:
    """Whether ``text`` (``1,234.56``, ``-0.35``, ``-``) shows ``value`` rounded as written."""
    text = text.strip().replace("*", "").replace(" %", "").replace(",", "")
    if text == "-":
        return value is None
    if value is None:
        return False
    decimals = len(text.split(".")[1]) if "." in text else 0
    return abs(float(text) - value) <= 0.5 * 10.0**-decimals + 1e-9


# ----------------------------------------------------------------------------- running


@dataclass
class Run:
    """How the test runs a block.

    ``script`` replaces the block (``None``: the block as written) and ``why`` says why;
    ``code`` is the exit code the doc states; ``verify`` checks the figures; ``setup``
    prepares inputs the doc describes but does not ship.
    """

    script: str | None = None
    why: str = ""
    code: int = 0
    slow: bool = False
    needs_shared: bool = False
    setup: Callable[[Path], None] | None = None
    verify: Callable[[Path, subprocess.CompletedProcess[str], Block], None] | None = None
    substitute: dict[str, str] = field(default_factory=dict)
    """Text replaced in the block and its shown output (paths the doc names in /tmp)."""


@dataclass
class Skip:
    """A block the test does not run, and why."""

    why: str


def _environment(tmp_path: Path) -> tuple[Path, dict[str, str]]:
    work = tmp_path / "repo"
    work.mkdir()
    for name in COPIED:
        shutil.copytree(ROOT / name, work / name, ignore=shutil.ignore_patterns("__pycache__"))
    (work / "docs").mkdir()
    if SHARED_DATA.exists():
        (tmp_path / "shared").symlink_to(SHARED_DATA.parent)
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    shim = bin_dir / "robocell"
    shim.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m robocell_cli "$@"\n')
    shim.chmod(0o755)
    env = {
        **os.environ,
        "PATH": f"{bin_dir}{os.pathsep}{Path(sys.executable).parent}{os.pathsep}"
        + os.environ.get("PATH", ""),
        "PYTHONPATH": str(ROOT),
        "COLUMNS": "200",
        # every progress line, as a terminal shows them (a log gets one every 5 s)
        "ROBOCELL_PROGRESS_SECONDS": "0",
    }
    env.pop("FORCE_COLOR", None)
    return work, env


NAMED_OUTPUTS = ("docs/estimator-profiles.png", "docs/experiments-physics-runs.png")
"""Repository files the docs' commands write when run in the repository (regenerated
figures); run here, they must stay as they are."""


def _repository_state() -> tuple[set[str], dict[str, int]]:
    """The repository's untracked files (``git status``) and the named outputs' mtimes.

    Only new files and the named outputs count: files being edited while the test runs
    (tracked, modified) are not the commands' doing.
    """
    try:
        done = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=all"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            timeout=60,
        )
        untracked = (
            {line[3:] for line in done.stdout.splitlines() if line.startswith("?? ")}
            if done.returncode == 0
            else set()
        )
    except (OSError, subprocess.SubprocessError):
        untracked = set()
    mtimes = {name: (ROOT / name).stat().st_mtime_ns for name in NAMED_OUTPUTS}
    return untracked, mtimes


def run_block(block: Block, spec: Run, tmp_path: Path) -> subprocess.CompletedProcess[str]:
    work, env = _environment(tmp_path)
    script = spec.script if spec.script is not None else block.script
    for old, new in spec.substitute.items():
        script = script.replace(old, new.format(tmp=tmp_path))
    if spec.setup is not None:
        spec.setup(tmp_path)
    before = _repository_state()
    done = subprocess.run(
        ["bash", "-c", "set -e\n" + script],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
        timeout=TIMEOUT_S,
    )
    untracked, mtimes = _repository_state()
    assert untracked <= before[0], f"doc commands wrote {sorted(untracked - before[0])}"
    assert mtimes == before[1], "a doc command rewrote a figure of docs/"
    return done


# ----------------------------------------------------------------------------- figures


def _doc(name: str) -> str:
    return (ROOT / name).read_text(encoding="utf-8")


def _json_lines(path: Path) -> list[dict[str, object]]:
    return [json.loads(line) for line in path.read_text().splitlines()]


def _shown_output(block: Block, spec: Run, tmp_path: Path) -> list[str]:
    lines = []
    for line in block.output:
        for old, new in spec.substitute.items():
            line = line.replace(old, new.format(tmp=tmp_path))
        lines.append(line)
    return lines


def verify_shown_output(
    tmp_path: Path, done: subprocess.CompletedProcess[str], block: Block
) -> None:
    """The block's shown output is what the command prints (stdout and stderr)."""
    spec = SPECS[block.key]
    assert isinstance(spec, Run)
    printed = (done.stdout + done.stderr).splitlines()
    assert printed == _shown_output(block, spec, tmp_path)


def verify_readme_examples(
    tmp_path: Path, done: subprocess.CompletedProcess[str], block: Block
) -> None:
    work = tmp_path / "repo"
    assert "FAILED" not in done.stdout
    # body-welding at +15 %: docs/experiments.md, Table 5.4 (controller, 99,882.83 J)
    body = json.loads((work / "body.json").read_text())
    table = markdown_table(_doc("docs/experiments.md"), "### Table 5.4: relaxed cycle time")
    row = next(r for r in table if r["cell"] == "body-welding")
    assert shown(row["energy_J"], body["energy"]["simulated"])
    assert "feasible for 'body-welding'" in done.stdout
    written = sorted(p.stem for p in (work / "out").glob("*.json"))
    expected = [p.stem for p in sorted((work / "cells").glob("*.yaml"))]
    expected = [c for c in expected if c not in ("physics-two-robots", "physics-three-robots")]
    assert written == expected
    for name in written:
        result = json.loads((work / "out" / f"{name}.json").read_text())
        assert result["stopped"] == "collision-free", name


def verify_batch(tmp_path: Path, done: subprocess.CompletedProcess[str], block: Block) -> None:
    work = tmp_path / "repo"
    rows = _json_lines(work / "results.jsonl")
    cells = sorted(str(p.relative_to(work)) for p in (work / "cells").glob("[!p]*.yaml"))
    assert sorted({str(r["cell"]) for r in rows}) == cells
    assert all(r["status"] == "optimal" and r["stopped"] == "collision-free" for r in rows)
    # figure-2-1: time optimum 12 s (docs/experiments.md, Table 5.1), relaxed by 10 %
    figure = {r["job"]: r for r in rows if r["cell"] == "cells/figure-2-1.yaml"}
    assert figure["energy relax=0%"]["cycle_time"] == pytest.approx(12.0, rel=1e-6)
    assert figure["energy relax=10%"]["cycle_time"] == pytest.approx(13.2, rel=1e-6)
    assert len((work / "results.csv").read_text().splitlines()) == len(rows) + 1


def _wrote(tmp_path: Path, stem: str, count: int) -> None:
    """The block wrote ``count`` PNG files named ``STEM.png``, ``STEM.*.png`` (non-empty)."""
    docs = tmp_path / "repo" / Path(stem).parent
    name = Path(stem).name
    written = sorted(p.name for p in docs.glob(f"{name}*.png") if p.stat().st_size > 0)
    assert len(written) == count, written


def verify_anytime_experiment(
    tmp_path: Path, done: subprocess.CompletedProcess[str], block: Block
) -> None:
    """docs/experiments.md, "Large cells": figure-2-1's energy runs proven, T's basis named."""
    text = " ".join(done.stdout.split())
    assert text.count("anytime, proven optimal") >= 3  # Tables 5.1, 5.2 (two rows), 5.4
    assert "cycle time basis: figure-2-1: time optimum 12 s" in text


def verify_baseline(tmp_path: Path, done: subprocess.CompletedProcess[str], block: Block) -> None:
    assert done.stdout.count("\n") > 0  # the first batch's table
    assert "regression" not in done.stdout + done.stderr


def verify_experiment_tables(
    tmp_path: Path, done: subprocess.CompletedProcess[str], block: Block
) -> None:
    """docs/experiments.md shows ``out/tables.md as written``: the four tables, verbatim."""
    written = (tmp_path / "repo" / "out" / "tables.md").read_text().strip()
    doc = _doc("docs/experiments.md")
    start = doc.index("### Table 5.1: energy optimisation at the time-optimal cycle time")
    end = doc.index("## Which time-optimal schedule is T")
    assert doc[start:end].strip() == written


PHYSICS_TABLES = (
    "#### Table 5.1: energy optimisation at the time-optimal cycle time",
    "#### Table 5.2: MILP versus simulated energy, measured profiles",
    "#### Table 5.3: MILP versus simulated energy, estimated profiles",
    "#### Table 5.4: relaxed cycle time",
)


PHYSICS_ENERGY_RTOL = 1e-3
"""A physics figure in kJ or J: within 0.1 % (the outputs test's energy tolerance,
tests/fixtures/outputs/README.md) plus half a unit of its last digit."""
PHYSICS_PCT_ATOL = 0.2
"""A physics percentage: within 0.2 points (a ratio of two energies each within 0.1 %)."""
PHYSICS_CYCLE_ATOL_S = 0.02
"""A physics cycle time: within one collision sample, 0.02 s."""


def shown_about(text: str, value: str, column: str) -> bool:
    """Whether the doc's ``text`` shows the tool's ``value`` (both as printed) within the
    physics tolerance of ``column``'s kind (kJ / J, %, s; others exactly)."""
    clean = [t.strip().replace(",", "").replace(" %", "") for t in (text, value)]
    if column in ("cell", "type") or "-" in (clean[0], clean[1]):
        return clean[0] == clean[1]
    doc, tool = (float(t) for t in clean)
    decimals = len(clean[0].split(".")[1]) if "." in clean[0] else 0
    half = 0.5 * 10.0**-decimals + 1e-9
    if column.endswith(("_kJ", "_J")):
        return abs(doc - tool) <= PHYSICS_ENERGY_RTOL * abs(tool) + half
    if column.endswith("_pct"):
        return abs(doc - tool) <= PHYSICS_PCT_ATOL + half
    if column.endswith("_s"):
        return abs(doc - tool) <= PHYSICS_CYCLE_ATOL_S + half
    return doc == tool


def verify_physics_tables(
    tmp_path: Path, done: subprocess.CompletedProcess[str], block: Block
) -> None:
    """physics-turntable's rows of the physics section's Tables 5.1-5.4 show what the tool
    wrote, within the physics tolerances (:func:`shown_about`): the loop's path, and so its
    last digits, depend on the processor."""
    written = (tmp_path / "repo" / "out" / "tables.md").read_text()
    doc = _doc("docs/experiments.md")
    physics = doc[doc.index("## Physics cells, with the estimator (E2)") :]
    for heading in PHYSICS_TABLES:
        ours = markdown_table(written, heading.removeprefix("#"))
        rows = [r for r in markdown_table(physics, heading) if r["cell"] == "physics-turntable"]
        assert rows and len(rows) == len(ours), heading
        for row, tool in zip(rows, ours, strict=True):
            assert row.keys() == tool.keys(), heading
            off = {k: (row[k], tool[k]) for k in row if not shown_about(row[k], tool[k], k)}
            assert not off, (heading, off)


def verify_solver_first(
    tmp_path: Path, done: subprocess.CompletedProcess[str], block: Block
) -> None:
    """The replay cells' rows of the solver-first table in docs/experiments.md."""
    runs = {r["cell"]: r for r in json.loads(done.stdout)}
    table = markdown_table(
        _doc("docs/experiments.md"),
        "same for both, energies simulated:",
    )
    checked = 0
    for row in table:
        if row["cell"] not in runs:
            continue  # the physics cells: not run (see SPECS)
        first = runs[row["cell"]]
        t_row = first["tables"]["5.1"][0]
        assert first["T_baseline"]["used"] == "solver-first"
        assert shown(row["T cycle, s"], t_row["cycle_time_s"])
        assert shown(row["T solver-first, kJ"], t_row["T_kJ"])
        _, solver_first = row["T -> T + E1, fastest-earliest / solver-first"].split("/")
        assert shown(solver_first.strip(), t_row["decrease_E1_pct"])
        checked += 1
    assert checked == 3


def _pick_place_listing() -> str:
    doc = _doc("docs/estimator.md")
    at = doc.index("## Cells used on this page")
    match = re.search(r"```yaml\n(.*?)```", doc[at:], re.S)
    assert match is not None
    return match.group(1)


def verify_estimator_evaluate(
    tmp_path: Path, done: subprocess.CompletedProcess[str], block: Block
) -> None:
    """The per-vertex table of docs/estimator.md (estimated / measured) and its mean."""
    assert (tmp_path / "repo" / "examples" / "physics-pick-place.yaml").read_text() == (
        _pick_place_listing()
    ), "the listing at the end of docs/estimator.md is the example file"
    vertices = {v["vertex"]: v for v in json.loads(done.stdout)["vertices"]}
    doc = _doc("docs/estimator.md")
    table = markdown_table(doc, "Per vertex with the shipped model")
    columns = {
        "E(d_min), kJ": ("E_dmin_j", 1e-3),
        "E(d_max), kJ": ("E_dmax_j", 1e-3),
        "E*, kJ": ("E_star_j", 1e-3),
        "d*, s": ("d_star_s", 1.0),
        "P_wait, W": ("waiting_power_w", 1.0),
    }
    assert sorted(r["vertex"] for r in table) == sorted(vertices)
    for row in table:
        vertex = vertices[row["vertex"]]
        for column, (key, scale) in columns.items():
            estimated, measured = row[column].split("/")
            assert shown(estimated, vertex["estimated"][key] * scale), (row["vertex"], column)
            assert shown(measured, vertex["measured"][key] * scale), (row["vertex"], column)
        assert shown(row["profile error"], vertex["profile_mape_pct"])
    mean = sum(v["profile_mape_pct"] for v in vertices.values()) / len(vertices)
    assert "**ours (shipped, retrained)** | **5.1 %**" in doc
    assert shown("5.1", mean)


def verify_estimator_files(
    tmp_path: Path, done: subprocess.CompletedProcess[str], block: Block
) -> None:
    from robocell_cli.estimator import load_model

    work = tmp_path / "repo"
    assert len((work / "estimator-train.csv").read_text().splitlines()) == 30 + 1
    model = load_model(work / "estimator.json")
    assert model.kind == "ours"


def setup_rcdoc(tmp_path: Path) -> None:
    """The broken copies of the running example docs/cell-format.md describes."""
    rcdoc = tmp_path / "rcdoc"
    rcdoc.mkdir(exist_ok=True)
    text = (ROOT / "cells" / "figure-2-1.yaml").read_text()

    def edited(*changes: tuple[str, str]) -> str:
        out = text
        for old, new in changes:
            assert out.count(old) == 1, old
            out = out.replace(old, new)
        return out

    # B1's wait_power and C2's energy_profile removed
    (rcdoc / "noenergy.yaml").write_text(
        edited(
            ("        wait_power: {before: 450.0, after: 470.0}\n", ""),
            ("        energy_profile: {-1: 27000.0, 0: 300.0, 1: 450.0}\n", ""),
        )
    )
    # B2's movement.min raised to 7.0, C1's post_wait misspelt, the link offset negative
    (rcdoc / "broken.yaml").write_text(
        edited(
            ("movement: {min: 2.0, max: 6.0}", "movement: {min: 7.0, max: 6.0}"),
            ("        post_wait: 2.0\n", "        post_wiat: 2.0\n"),
            ("offset: 2.0}", "offset: -2.0}"),
        )
    )


README_LOOP_CELLS = "cells/[!p]*.yaml cells/physics-two-positions.yaml cells/physics-turntable.yaml"
"""The README loop's cells here: all but the two long physics cells."""
REPLAY_CELLS = "cells/[!p]*.yaml"
"""The example cells measured by the replay simulator (not ``physics-*``)."""
WHY_REPLAY = (
    "the README runs every cell; the batch runs only the replay cells here, because the "
    "physics cells take about 4 minutes in two jobs (the README loop above runs them "
    "through optimise, and tests/test_physics_cells.py through the loop)"
)


def _has_urdf_extra() -> bool:
    """Whether the optional extra robocell[urdf] (Pinocchio, coal) can be imported."""
    try:
        import coal  # noqa: F401
        import pinocchio  # noqa: F401
    except ImportError:
        return False
    return True


SPECS: dict[tuple[str, str], Run | Skip] = {
    (
        "docs/plots.md",
        "robocell optimise cells/figure-2-1.yaml --plot docs/plots-figure-2-1.png",
    ): Run(verify=lambda tmp, done, block: _wrote(tmp, "docs/plots-figure-2-1", 3)),
    (
        "docs/plots.md",
        "robocell pareto cells/figure-2-1.yaml --steps 6 --relax 40 "
        "--plot docs/plots-figure-2-1.pareto.png",
    ): Run(verify=lambda tmp, done, block: _wrote(tmp, "docs/plots-figure-2-1.pareto", 1)),
    (
        "docs/plots.md",
        "robocell simulate cells/body-welding.yaml --plot docs/plots-body-welding-collisions.png",
    ): Run(verify=lambda tmp, done, block: _wrote(tmp, "docs/plots-body-welding-collisions", 1)),
    (
        "docs/plots.md",
        "robocell simulate c12.yaml --plot docs/plots-12-robots-collisions.png",
    ): Run(verify=lambda tmp, done, block: _wrote(tmp, "docs/plots-12-robots-collisions", 1)),
    ("docs/plots.md", "robocell generate --robots 12 --seed 3 --out gen"): Skip(
        why="a 40-s anytime solve of a 12-robot cell whose time limit binds (the picture "
        "differs from run to run) and six pages of profiles: tests/output/test_plots.py "
        "checks pages, labels and the power total on smaller cells"
    ),
    (
        "docs/plots.md",
        "robocell pareto gen/generated-R12-3.yaml --anytime --cycle 66.053413 --steps 4 "
        "--relax 15 --time-limit 40 --plot docs/plots-12-robots.pareto.png",
    ): Skip(
        why="four 40-s anytime solves of the 12-robot cell above whose time limits bind; "
        "tests/cli/test_pareto.py runs pareto --anytime --plot on figure-2-1 against the "
        "exact sweep"
    ),
    (
        "docs/plots.md",
        "robocell experiment gen/generated-R12-3.yaml --anytime --cycle 66.053413 "
        "--time-limit 40 --plot docs/plots-12-robots.runs.png",
    ): Skip(
        why="the full-speed baseline, T and two 40-s anytime solves of the 12-robot cell "
        "above, whose time limits bind (about 3 minutes; the picture differs from run to "
        "run); tests/cli/test_experiment_anytime.py runs experiment --anytime --plot on "
        "figure-2-1 against the exact experiment"
    ),
    (
        "docs/experiments.md",
        "robocell experiment cells/figure-2-1.yaml --anytime --time-limit 30",
    ): Run(verify=verify_anytime_experiment),
    (
        "README.md",
        "python3 -m venv .venv && . .venv/bin/activate && pip install -e '.[dev]' "
        "&& robocell optimise cells/figure-2-1.yaml",
    ): Run(
        script="robocell optimise cells/figure-2-1.yaml",
        why="installing into a new virtual environment needs the network; the test runs "
        "the command the line ends with",
    ),
    (
        "README.md",
        "robocell optimise cells/body-welding.yaml --relax 15 --json --out body.json",
    ): Run(
        script="robocell optimise cells/body-welding.yaml --relax 15 --json --out body.json\n"
        "robocell check cells/body-welding.yaml body.json\n"
        "mkdir -p out\n"
        f'for c in {README_LOOP_CELLS}; do robocell optimise "$c" --json -q > '
        '"out/$(basename "$c" .yaml).json" || echo "FAILED $c"; done',
        why="the loop leaves out physics-two-robots and physics-three-robots (about 1.5 "
        "minutes of the loop's 2; tests/test_physics_cells.py runs both through optimise's "
        "loop); the block is otherwise as written",
        slow=True,
        verify=verify_readme_examples,
    ),
    (
        "README.md",
        "robocell batch cells/*.yaml --relax 0 --relax 10 --jobs 2 --csv results.csv "
        "--jsonl results.jsonl",
    ): Run(
        script="robocell batch cells/[!p]*.yaml --relax 0 --relax 10 --jobs 2 --csv results.csv "
        "--jsonl results.jsonl",
        why=WHY_REPLAY,
        slow=True,
        verify=verify_batch,
    ),
    ("README.md", "robocell batch cells/*.yaml --relax 0 --relax 10 --jsonl baseline.jsonl"): Run(
        script="robocell batch cells/[!p]*.yaml --relax 0 --relax 10 --jsonl baseline.jsonl\n"
        "robocell batch cells/[!p]*.yaml --relax 0 --relax 10 -q --expect baseline.jsonl "
        "--tolerance 0.5",
        why=WHY_REPLAY,
        slow=True,
        verify=verify_baseline,
    ),
    (
        "docs/benchmarks.md",
        "robocell generate --robots 5 --seed 1 --config "
        "../shared/data/bukata/generator/small_cells.cfg -o .",
    ): Run(
        script="python benchmarks/generate.py --robots 12 --vertices 25 --zones 100 --links 24 "
        "--seed 1 --out cell.yaml\n"
        "robocell optimise cell.yaml --json -q --out result.json\n"
        "if [ -d ../shared/data ]; then robocell generate --robots 5 --seed 1 --config "
        "../shared/data/bukata/generator/small_cells.cfg -o .; fi",
        why="benchmarks/run.py and benchmarks/alternatives.py are the benchmarks themselves "
        "(minutes; speed is measured there, not in tests); the generator line needs the "
        "shared Bukata data and runs only where it exists",
        slow=True,
    ),
    ("docs/bukata-format.md", "robocell import bukata FILE.xml [--out DIR] [--force]"): Run(
        script="cp ../fixture.xml FILE.xml\nrobocell import bukata FILE.xml --out DIR\n"
        "robocell import bukata FILE.xml --out DIR --force\n"
        "robocell validate DIR/*.yaml",
        why="a synopsis: FILE.xml is the test fixture tests/fixtures/bukata/minimal.xml",
        setup=lambda tmp: shutil.copy(
            ROOT / "tests/fixtures/bukata/minimal.xml", tmp / "fixture.xml"
        ),
    ),
    ("README.md", "pip install -e '.[urdf]' && robocell optimise cells/urdf-two-arms.yaml"): (
        Run(
            script="robocell optimise cells/urdf-two-arms.yaml",
            why="the extra is installed already; installing into the test's environment is "
            ".ci/run's job (it installs robocell[urdf])",
        )
        if _has_urdf_extra()
        else Skip(why="needs the optional extra robocell[urdf] (pip install 'robocell[urdf]')")
    ),
    ("docs/cell-format.md", "robocell validate cells/figure-2-1.yaml"): Run(
        verify=verify_shown_output
    ),
    ("docs/cell-format.md", "robocell optimise /tmp/rcdoc/noenergy.yaml"): Run(
        code=2,
        setup=setup_rcdoc,
        substitute={"/tmp/rcdoc/": "{tmp}/rcdoc/"},
        verify=verify_shown_output,
    ),
    ("docs/cell-format.md", "robocell validate /tmp/rcdoc/broken.yaml"): Run(
        code=2,
        setup=setup_rcdoc,
        substitute={"/tmp/rcdoc/": "{tmp}/rcdoc/"},
        verify=verify_shown_output,
    ),
    (
        "docs/estimator.md",
        "robocell estimator generate --count 2000 --seed 2019 --paths mixed "
        "--jobs 2 --out estimator-train.csv",
    ): Run(
        script="robocell estimator generate --count 30 --seed 2019 --paths mixed --jobs 2 "
        "--out estimator-train.csv\n"
        "robocell estimator generate --count 20 --seed 7 --paths mixed --jobs 2 "
        "--out estimator-holdout.csv\n"
        "robocell estimator train estimator-train.csv --model ours --holdout "
        "estimator-holdout.csv --out estimator.json",
        why="the 2000-row training set takes about 20 minutes to generate; the test "
        "generates 30 and 20 rows with the same seeds and options and trains on them",
        slow=True,
        verify=verify_estimator_files,
    ),
    (
        "docs/estimator.md",
        "robocell estimator evaluate examples/physics-pick-place.yaml "
        "--simulator physics --plot docs/estimator-profiles.png",
    ): Run(
        script="robocell estimator evaluate examples/physics-pick-place.yaml --simulator physics "
        "--plot docs/estimator-profiles.png --json",
        why="--json added to read the figures",
        slow=True,
        verify=verify_estimator_evaluate,
    ),
    (
        "docs/experiments.md",
        "robocell experiment cells/figure-2-1.yaml "
        "cells/turntable-handover.yaml cells/body-welding.yaml --out-dir out/",
    ): Run(slow=True, verify=verify_experiment_tables),
    ("docs/experiments.md", "robocell experiment CELL --baseline solver-first"): Run(
        script="robocell experiment cells/figure-2-1.yaml cells/turntable-handover.yaml "
        "cells/body-welding.yaml --baseline solver-first --json -q",
        why="CELL is a placeholder: the three replay cells of the table (its physics rows "
        "take minutes, see the next block)",
        slow=True,
        verify=verify_solver_first,
    ),
    (
        "docs/experiments.md",
        "robocell experiment cells/physics-turntable.yaml "
        "cells/physics-two-robots.yaml cells/physics-three-robots.yaml --energy "
        "measured+estimator --out-dir out/ --plot docs/experiments-physics-runs.png",
    ): Run(
        script="robocell experiment cells/physics-turntable.yaml --energy measured+estimator "
        "--out-dir out/ --plot docs/experiments-physics-runs.png",
        why="the three physics cells take minutes (the page says how long), beyond the CI "
        "budget: the test runs physics-turntable (about 15 s of CPU) and checks its rows "
        "of the four tables; the other two cells' rows are not checked here",
        slow=True,
        verify=verify_physics_tables,
    ),
}
"""How each doc block is run (see the module docstring)."""


def test_every_doc_command_has_a_spec() -> None:
    """A doc command without a spec, or a spec whose command left the docs, fails here."""
    keys = [b.key for b in all_blocks()]
    assert len(keys) == len(set(keys)), "two blocks start with the same command"
    assert sorted(set(keys) - set(SPECS)) == [], "doc commands without a spec in SPECS"
    assert sorted(set(SPECS) - set(keys)) == [], "specs of commands no doc has"
    for spec in SPECS.values():
        if isinstance(spec, Run) and spec.script is not None:
            assert spec.why, "a replaced command says why"


def test_the_parser_reads_blocks_as_written(tmp_path: Path) -> None:
    doc = tmp_path / "x.md"
    doc.write_text(
        "text `robocell inline` is prose\n"
        "```\n"
        "robocell a --x 1 \\\n    --y 2   # a comment\n"
        'mkdir -p out && echo "# not a comment"\n'
        "```\n"
        "```python\nrobocell = 1\n```\n"
        "```\n$ robocell b\nshown output\n```\n"
    )
    first, second = doc_blocks(doc)
    assert first.commands == ("robocell a --x 1 --y 2", 'mkdir -p out && echo "# not a comment"')
    assert second.commands == ("robocell b",) and second.output == ("shown output",)
    assert shown("1,234.57", 1234.565) and not shown("1,234.57", 1234.58)
    assert shown("-", None) and not shown("10.50", 10.4)


def _params() -> list[object]:
    params = []
    for key, spec in SPECS.items():
        marks = []
        if isinstance(spec, Skip):
            marks.append(pytest.mark.skip(reason=spec.why))
        elif spec.slow:
            marks.append(pytest.mark.slow)
        params.append(pytest.param(key, id=f"{key[0]}:{key[1][:60]}", marks=marks))
    return params


@pytest.mark.parametrize("key", _params())
def test_doc_command(key: tuple[str, str], tmp_path: Path) -> None:
    spec = SPECS[key]
    assert isinstance(spec, Run)
    if spec.needs_shared and not (SHARED_DATA / "bukata").exists():
        pytest.skip(shared_data_skip_reason("bukata"))
    block = next(b for b in all_blocks() if b.key == key)
    done = run_block(block, spec, tmp_path)
    assert done.returncode == spec.code, done.stdout[-3000:] + done.stderr[-3000:]
    if spec.verify is not None:
        spec.verify(tmp_path, done, block)
