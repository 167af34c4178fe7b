"""A seeded generator of robotic cells with alternatives (positions, paths, free orders).

Written for robocell from the description of the parameters of Bukata et al.'s instance
generator (``docs/bukata-format.md``; its ``.cfg`` files can be read with
:func:`parse_cfg`), not from that generator's source.  Each robot of a line does:

    take (from the previous robot's table) -> serial sequences of subtasks, the sequences in
    any order, each sequence's subtasks in a fixed order -> put (on the next robot's table)
    -> home (closes the cycle) -> take ...

The first robot takes from, and the last puts onto, a feeder of its own.  Every static
activity has 1..k alternative positions (points), each with its own motors-on power and
idle-mode powers; every allowed succession gets paths between position pairs (all pairs
along the default order, so one choice is always feasible; a random half of the pairs
elsewhere, at least one per position), each with random duration bounds and energy
function ``a/t + b + c*t``.  Neighbouring robots hand the part over on a table: the take may
end only after the put robot left the table (height 0), and the next put only after the
taking robot left it (height 1); the table's positions are paired (compatible positions).
Collision zones join random positions/paths of neighbouring robots.  The production cycle
time is a dilatation factor times the shortest cycle of the default choice (solved
exactly by the time MILP), or, where the default choice has no collision-free schedule at
that longer cycle time, a shorter one at which it has (:func:`_feasible_cycle`).  (Feasibility
is not monotone in the cycle time: the hand-overs tie neighbouring robots' activities
together within bounded stays, so the only slack of a robot is its wait at home, and a zone
whose phases could be ordered across the cycle boundary at a short cycle time may be
impossible to order at a longer one.  On the 12-robot set this happens for seed 2 (the
default choice has no schedule at any cycle time from the dilated one on).)

Every robot of a line runs at the one cycle time, but each draws its own durations and stay
limits: a robot's default choice cannot take longer than the sum of its longest movements
and its stay limits, nor less than the sum of its shortest movements and post-waits.  Where
a robot's longest cycle is shorter than another's shortest (2 robots, seed 179: R1 at most
48.4 s, R2 at least 49.7 s), the line has no common cycle time; the generator then lifts
the stay limit of that robot's home vertex (``max_stay: null``: it may wait at home as long
as the line needs, :func:`_lift_short_robots`).  Only such cells change: without the repair
they had no schedule at all.  A line whose default choice still has no schedule (its zones
or hand-overs cannot be ordered at any cycle time) is refused with a
:class:`~robocell_cli.errors.NoScheduleError`.

The parameters are bounded (:func:`parameter_problems`: at most :data:`MAX_POINTS`
positions per static activity, :data:`MAX_SEQUENCES` sequences of at most
:data:`MAX_SEQUENCE_LENGTH` subtasks, :data:`MAX_COLLISIONS` zones, :data:`MAX_POWER_MODES`
power modes, a dilatation of at most :data:`MAX_DILATATION`), so that drawing a cell takes
seconds, not minutes; :func:`parse_cfg` reports each bad ``.cfg`` value with its line.

All randomness comes from one ``random.Random(seed)``: the same parameters and seed give
the same cell.
"""

from __future__ import annotations

import itertools
import math
import random
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from robocell_cli.cell.graph import CellGraph, build_graph
from robocell_cli.cell.model import Cell
from robocell_cli.errors import InputError, NoScheduleError, Problem
from robocell_cli.io import read_text
from robocell_cli.milp.backends import SolveOptions
from robocell_cli.solve.optimise import fastest_at_cycle, optimise_time

Range = tuple[float, float]

_EXACT = SolveOptions(time_limit=None, threads=1)
"""The generator's solves: no time limit (a limit would make the cell depend on the
machine's load), one thread (deterministic)."""

MIN_ROBOTS, MAX_ROBOTS = 2, 12
"""Robots of a line."""
MAX_POINTS = 10
"""Alternative positions per static activity (the public ``.cfg`` sets: at most 4).  A
succession along the default order gets a path for every pair of positions, so paths grow
with the square of this."""
MAX_SEQUENCES = 10
"""Serial sequences per robot (the public sets: at most 4)."""
MAX_SEQUENCE_LENGTH = 10
"""Subtasks per sequence (the public sets: at most 5)."""
MAX_COLLISIONS = 10_000
"""Collision zones per cell (the public ``large_cells.cfg``: 1,000 to 2,000)."""
MAX_POWER_MODES = 10
"""Power modes, motors on included (the public sets: 3)."""
MAX_DILATATION = 10.0
"""Largest dilatation factor (the public sets: at most 1.5)."""
MAX_DEGREE = 6
"""Largest absolute degree of an energy function (the cell format's limit)."""


class ParameterError(ValueError):
    """Invalid generator parameters; :attr:`problems` lists (attribute, message) pairs."""

    def __init__(self, problems: list[tuple[str, str]]) -> None:
        self.problems = problems
        super().__init__("; ".join(f"{name}: {message}" for name, message in problems))


@dataclass(frozen=True)
class GeneratorParameters:
    """What a generated cell looks like; every range is (low, high), drawn uniformly.

    Attributes
    ----------
    robots
        Number of robots of the line.
    mode_power, mode_min_idle
        Per power mode (the first is motors on): input power range, W, and minimal idle
        time range, s.
    movement_min, movement_prolongation
        A path's dm_min, s, and dm_max - dm_min, s.
    energy_coefficients
        Ranges of the energy function's coefficients, one per degree of ``degrees``.
    degrees
        Degrees of the energy function (``a/t + b + c*t``: -1, 0, 1).
    static_min, static_prolongation
        A static activity's minimal duration (post_wait), s, and max_stay - post_wait, s.
    points
        Alternative positions per static activity (integer range).
    sequences, sequence_length
        Serial sequences per robot (in free order) and subtasks per sequence.
    collisions
        Number of collision zones (integer range).
    dilatation
        Cycle time = dilatation * the default choice's shortest cycle (less where the
        default choice cannot run at that: :func:`_feasible_cycle`).
    idle_modes
        How many of the power modes after motors on each robot has (integer range).
    """

    robots: int = 2
    mode_power: tuple[Range, ...] = ((50.0, 100.0), (40.0, 40.0), (15.0, 15.0))
    mode_min_idle: tuple[Range, ...] = ((0.0, 0.0), (0.5, 1.3), (20.0, 35.0))
    movement_min: Range = (0.5, 2.0)
    movement_prolongation: Range = (0.0, 12.0)
    energy_coefficients: tuple[Range, ...] = ((250.0, 350.0), (0.0, 60.0), (60.0, 85.0))
    degrees: tuple[int, ...] = (-1, 0, 1)
    static_min: Range = (0.0, 5.0)
    static_prolongation: Range = (0.0, 40.0)
    points: Range = (1, 4)
    sequences: Range = (1, 4)
    sequence_length: Range = (1, 5)
    collisions: Range = (20, 50)
    dilatation: Range = (1.10, 1.20)
    idle_modes: Range = (0, 2)

    def __post_init__(self) -> None:
        problems = parameter_problems(self)
        if problems:
            raise ParameterError(problems)


def _range_problem(
    r: Range, *, minimum: float, strict: bool = False, maximum: float | None = None
) -> str | None:
    """What is wrong with a (low, high) range, or ``None``."""
    if len(r) != 2:
        return f"expected a (low, high) pair, got {len(r)} value(s)"
    low, high = r
    if not all(isinstance(x, int | float) and math.isfinite(x) for x in r):
        return f"must be finite numbers, got {low!r} {high!r}"
    if low < minimum or (strict and low == minimum):
        return f"must be {'>' if strict else '>='} {minimum:g}, got {low:g}"
    if low > high:
        return f"low {low:g} is above high {high:g}"
    if maximum is not None and high > maximum:
        return f"must be at most {maximum:g}, got {high:g}"
    return None


def _count_problem(r: Range, minimum: int, maximum: int) -> str | None:
    """What is wrong with an integer (low, high) range, or ``None``."""
    problem = _range_problem(r, minimum=minimum, maximum=maximum)
    if problem is None and any(x != int(x) for x in r):
        return f"must be integers, got {r[0]:g} {r[1]:g}"
    return problem


def parameter_problems(params: GeneratorParameters) -> list[tuple[str, str]]:
    """Every invalid or unbounded value of ``params``, as (attribute, message) pairs."""
    problems: list[tuple[str, str]] = []

    def note(name: str, problem: str | None) -> None:
        if problem is not None:
            problems.append((name, problem))

    if isinstance(params.robots, bool) or not isinstance(params.robots, int):
        note("robots", f"must be an integer, got {params.robots!r}")
    elif not MIN_ROBOTS <= params.robots <= MAX_ROBOTS:
        note("robots", f"must be in {MIN_ROBOTS}..{MAX_ROBOTS}, got {params.robots}")
    if not 1 <= len(params.mode_power) <= MAX_POWER_MODES:
        note("mode_power", f"give 1 to {MAX_POWER_MODES} power modes, got {len(params.mode_power)}")
    if len(params.mode_min_idle) != len(params.mode_power):
        note("mode_min_idle", "give a minimal idle range for every power mode")
    for name in ("mode_power", "mode_min_idle"):
        for k, r in enumerate(getattr(params, name)):
            problem = _range_problem(r, minimum=0.0)
            note(name, problem and f"mode {k + 1}: {problem}")
    note("movement_min", _range_problem(params.movement_min, minimum=0.0, strict=True))
    note("movement_prolongation", _range_problem(params.movement_prolongation, minimum=0.0))
    if len(params.energy_coefficients) != len(params.degrees):
        note("energy_coefficients", "give one coefficient range per degree")
    for d, r in zip(params.degrees, params.energy_coefficients, strict=False):
        problem = _range_problem(r, minimum=0.0)
        note("energy_coefficients", problem and f"degree {d}: {problem}")
    if not params.degrees or len(set(params.degrees)) != len(params.degrees):
        note("degrees", "give distinct degrees")
    if any(abs(d) > MAX_DEGREE for d in params.degrees):
        note("degrees", f"must lie in -{MAX_DEGREE}..{MAX_DEGREE}, got {list(params.degrees)}")
    note("static_min", _range_problem(params.static_min, minimum=0.0))
    note("static_prolongation", _range_problem(params.static_prolongation, minimum=0.0))
    note("points", _count_problem(params.points, 1, MAX_POINTS))
    note("sequences", _count_problem(params.sequences, 1, MAX_SEQUENCES))
    note("sequence_length", _count_problem(params.sequence_length, 1, MAX_SEQUENCE_LENGTH))
    note("collisions", _count_problem(params.collisions, 0, MAX_COLLISIONS))
    note("dilatation", _range_problem(params.dilatation, minimum=1.0, maximum=MAX_DILATATION))
    note("idle_modes", _count_problem(params.idle_modes, 0, max(0, len(params.mode_power) - 1)))
    return problems


CFG_GROUPS = (
    ("robots", 1),
    ("mode_power", -2),
    ("mode_min_idle", -2),
    ("movement", 4),
    ("energy_coefficients", -2),
    ("degrees", 2),
    ("static", 4),
    ("points", 2),
    ("sequences", 2),
    ("sequence_length", 2),
    ("vertex_degree", 2),
    ("table_handover_probability", 1),
    ("robot_handover_probability", 1),
    ("collisions", 2),
    ("dilatation", 2),
)
"""The value lines of a generator ``.cfg`` file, in order: the name robocell gives each in
messages, and how many values it holds (negative: any positive multiple of that many)."""

_CFG_GROUP_OF = {
    "robots": "robots",
    "mode_power": "mode_power",
    "idle_modes": "mode_power",
    "mode_min_idle": "mode_min_idle",
    "movement_min": "movement",
    "movement_prolongation": "movement",
    "energy_coefficients": "energy_coefficients",
    "degrees": "degrees",
    "static_min": "static",
    "static_prolongation": "static",
    "points": "points",
    "sequences": "sequences",
    "sequence_length": "sequence_length",
    "collisions": "collisions",
    "dilatation": "dilatation",
}
"""The ``.cfg`` line that gives each attribute of :class:`GeneratorParameters`."""


def parse_cfg(text: str, file: str = "<cfg>", robots: int | None = None) -> GeneratorParameters:
    """Parameters from a generator ``.cfg`` text (``#`` comments, one value group a line).

    The groups, in order (:data:`CFG_GROUPS`): robots; mode powers; mode minimal idle
    times; movement minimal duration and prolongation; energy coefficients; degree range;
    static minimal duration and prolongation; points per static activity; serial sequences;
    sequence length; vertex degree (not used: the order graph follows from the sequences);
    table-handover probability; robot-handover probability; collisions; dilatation.

    Parameters
    ----------
    text
        The file's text.
    file
        File name used in problems.
    robots
        The robot count to use instead of the file's (whose line must still be a number).

    Raises
    ------
    InputError
        With one problem per bad line (file, line, group name): a missing or extra line, a
        wrong number of values, a value that is not a finite number, or one out of range
        or beyond the generator's bounds (:func:`parameter_problems`).
    """
    groups: list[list[float]] = []
    lines: list[int] = []
    problems: list[Problem] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if len(groups) == len(CFG_GROUPS):
            problems.append(
                Problem(file, number, None, "", f"more than {len(CFG_GROUPS)} value lines")
            )
            break
        key, size = CFG_GROUPS[len(groups)]
        numbers = []
        for word in line.split():
            try:
                value = float(word)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                problems.append(Problem(file, number, None, key, f"not a finite number: {word!r}"))
            numbers.append(value)
        if (size > 0 and len(numbers) != size) or (
            size < 0 and (not numbers or len(numbers) % -size)
        ):
            expected = f"{size}" if size > 0 else f"a multiple of {-size}"
            problems.append(
                Problem(file, number, None, key, f"expected {expected} values, got {len(numbers)}")
            )
        groups.append(numbers)
        lines.append(number)
    if problems:
        raise InputError(problems)
    if len(groups) < len(CFG_GROUPS):
        missing = ", ".join(key for key, _ in CFG_GROUPS[len(groups) :])
        raise InputError.at(
            file, f"expected {len(CFG_GROUPS)} value lines, got {len(groups)} (missing: {missing})"
        )

    def pairs(values: list[float]) -> tuple[Range, ...]:
        return tuple((values[k], values[k + 1]) for k in range(0, len(values), 2))

    g = dict(zip((key for key, _ in CFG_GROUPS), groups, strict=True))
    degree_range = (g["degrees"][0], g["degrees"][1])
    degree_problem = _count_problem(degree_range, -MAX_DEGREE, MAX_DEGREE)
    if degree_problem is not None:
        raise InputError([Problem(file, lines[5], None, "degrees", degree_problem)])
    modes = pairs(g["mode_power"])
    values: dict[str, Any] = {
        "robots": g["robots"][0],
        "mode_power": modes,
        "mode_min_idle": pairs(g["mode_min_idle"]),
        "movement_min": (g["movement"][0], g["movement"][1]),
        "movement_prolongation": (g["movement"][2], g["movement"][3]),
        "energy_coefficients": pairs(g["energy_coefficients"]),
        "degrees": tuple(range(int(degree_range[0]), int(degree_range[1]) + 1)),
        "static_min": (g["static"][0], g["static"][1]),
        "static_prolongation": (g["static"][2], g["static"][3]),
        "points": (g["points"][0], g["points"][1]),
        "sequences": (g["sequences"][0], g["sequences"][1]),
        "sequence_length": (g["sequence_length"][0], g["sequence_length"][1]),
        "collisions": (g["collisions"][0], g["collisions"][1]),
        "dilatation": (g["dilatation"][0], g["dilatation"][1]),
        "idle_modes": (0, len(modes) - 1),
    }
    if robots is not None:
        values["robots"] = robots
    elif values["robots"] == int(values["robots"]):
        values["robots"] = int(values["robots"])
    line_of = {key: line for (key, _), line in zip(CFG_GROUPS, lines, strict=True)}
    try:
        return GeneratorParameters(**values)
    except ParameterError as exc:
        raise InputError(
            [
                Problem(
                    file,
                    line_of[_CFG_GROUP_OF[name]],
                    None,
                    _CFG_GROUP_OF[name],
                    message if name == _CFG_GROUP_OF[name] else f"{name} {message}",
                )
                for name, message in exc.problems
            ]
        ) from None


def load_cfg(path: str | Path, robots: int | None = None) -> GeneratorParameters:
    """Parameters from a generator ``.cfg`` file, read within the input limit.

    Raises
    ------
    InputError
        If the file cannot be read, is over the input limit, or is not a valid
        configuration (:func:`parse_cfg`, which ``robots`` is passed to).
    """
    return parse_cfg(read_text(path), str(path), robots)


def _uniform(rng: random.Random, r: Range) -> float:
    return round(rng.uniform(r[0], r[1]), 6)


def _integer(rng: random.Random, r: Range) -> int:
    return rng.randint(int(r[0]), int(r[1]))


def default_name(params: GeneratorParameters, seed: int) -> str:
    """The name :func:`generate_cell` gives a cell by default: ``generated-R<robots>-<seed>``."""
    return f"generated-R{params.robots}-{seed}"


def generate_cell(
    params: GeneratorParameters, seed: int, name: str | None = None, solver: str = "scip"
) -> Cell:
    """A validated cell with alternatives, deterministic in ``params`` and ``seed``.

    Parameters
    ----------
    params
        What to generate.
    seed
        Seed of the one random generator used.
    name
        Cell name (default ``generated-R<robots>-<seed>``, :func:`default_name`).
    solver
        MILP backend for the default choice's shortest cycle (sets the cycle time).

    Raises
    ------
    NoScheduleError
        If the default choice has no collision-free schedule at any cycle time.
    """
    rng = random.Random(seed)
    name = name or default_name(params, seed)
    robots: list[dict[str, Any]] = []
    tables: list[tuple[str, str]] = []  # (put vertex of robot r, take vertex of robot r+1)
    extra_modes = [
        (f"mode{k}", params.mode_power[k], params.mode_min_idle[k])
        for k in range(1, len(params.mode_power))
    ]
    for r in range(params.robots):
        rname = f"R{r + 1}"
        modes = extra_modes[: _integer(rng, params.idle_modes)]
        idle_modes = [
            {"name": m, "min_idle": _uniform(rng, idle), "power": _uniform(rng, power)}
            for m, power, idle in modes
        ]
        sequences = [
            [f"{rname}-q{s + 1}t{t + 1}" for t in range(_integer(rng, params.sequence_length))]
            for s in range(_integer(rng, params.sequences))
        ]
        take, put, home = f"{rname}-take", f"{rname}-put", f"{rname}-home"
        table_points = _integer(rng, params.points)
        names = [take, *(t for seq in sequences for t in seq), put, home]
        count = {n: _integer(rng, params.points) for n in names}
        count[put] = count[take] = table_points
        if r > 0:  # the take shares the previous robot's table
            count[take] = len(robots[r - 1]["vertices"][-2]["positions"])
        positions = {
            n: [
                {"name": f"p{k + 1}", "wait_power": _uniform(rng, params.mode_power[0])}
                for k in range(count[n])
            ]
            for n in names
        }
        # allowed successions; the default order is take, sequences in order, put, home
        preds: dict[str, list[str]] = {n: [] for n in names}
        default = [take, *(t for seq in sequences for t in seq), put, home]
        default_pred = {default[k]: default[k - 1] for k in range(len(default))}
        for s, seq in enumerate(sequences):
            for a, b in itertools.pairwise(seq):
                preds[b].append(a)
            preds[seq[0]].append(take)
            for o, other in enumerate(sequences):
                if o != s:
                    preds[seq[0]].append(other[-1])
            preds[put].append(seq[-1])
        preds[home].append(put)
        preds[take].append(home)
        vertices = []
        for n in names:
            paths = []
            for src in preds[n]:
                full = default_pred[n] == src
                pairs = [(p, q) for p in range(count[src]) for q in range(count[n])]
                chosen = [pq for pq in pairs if full or rng.random() < 0.5]
                if not chosen:
                    chosen = [rng.choice(pairs)]
                for p, q in chosen:
                    lo = _uniform(rng, params.movement_min)
                    paths.append(
                        {
                            "name": f"{src.removeprefix(rname + '-')}p{p + 1}-p{q + 1}",
                            "from": src,
                            "from_position": f"p{p + 1}",
                            "to_position": f"p{q + 1}",
                            "movement": {
                                "min": lo,
                                "max": round(lo + _uniform(rng, params.movement_prolongation), 6),
                            },
                            "energy_profile": {
                                d: _uniform(rng, c)
                                for d, c in zip(
                                    params.degrees, params.energy_coefficients, strict=True
                                )
                            },
                        }
                    )
            low = _uniform(rng, params.static_min)
            vertices.append(
                {
                    "name": n,
                    "positions": positions[n],
                    "paths": paths,
                    "post_wait": low,
                    "max_stay": round(low + _uniform(rng, params.static_prolongation), 6),
                }
            )
        robots.append({"name": rname, "vertices": vertices, "idle_modes": idle_modes})
        if r > 0:
            tables.append((f"R{r}-put", take))
    _lift_short_robots(robots)
    links: list[dict[str, Any]] = []
    compatible: list[dict[str, Any]] = []
    for put, take in tables:
        links.append({"from": put, "to": take, "type": "leave_to_end"})
        links.append({"from": take, "to": put, "type": "leave_to_end", "height": 1})
        put_count = len(_vertex(robots, put)["positions"])
        for k in range(put_count):
            compatible.append(
                {
                    "between": [
                        {"vertex": put, "position": f"p{k + 1}"},
                        {"vertex": take, "position": f"p{k + 1}"},
                    ]
                }
            )
    zones = _zones(robots, rng, _integer(rng, params.collisions))
    data: dict[str, Any] = {
        "name": name,
        "description": f"Generated by robocell (seed {seed}, {params.robots} robots).",
        "cycles": "free",
        "robots": robots,
        "links": links,
        "collision_zones": zones,
        "compatible_positions": compatible,
    }
    cell = Cell.model_validate(data)
    fixed = _default_choice_graph(data)
    fastest = _shortest_cycle(fixed, solver, data["name"], seed)
    cycle = _feasible_cycle(fixed, fastest, _uniform(rng, params.dilatation), solver)
    return cell.model_copy(update={"cycle_time": cycle})


def _energy(rng: random.Random, params: GeneratorParameters) -> dict[int, float]:
    """A random energy function, degree -> coefficient."""
    pairs = zip(params.degrees, params.energy_coefficients, strict=True)
    return {d: _uniform(rng, c) for d, c in pairs}


def _vertex(robots: list[dict[str, Any]], name: str) -> dict[str, Any]:
    for robot in robots:
        for v in robot["vertices"]:
            if v["name"] == name:
                return v
    raise KeyError(name)


def _zones(robots: list[dict[str, Any]], rng: random.Random, count: int) -> list[dict[str, Any]]:
    """Random zones between alternatives of neighbouring robots (W at a position, M on a path)."""
    zones: list[dict[str, Any]] = []
    seen: set[str] = set()
    attempts = 0
    while len(zones) < count and attempts < 20 * count:
        attempts += 1
        r = rng.randrange(len(robots) - 1)
        sides = []
        for robot in (robots[r], robots[r + 1]):
            v = rng.choice(robot["vertices"])
            if rng.random() < 0.5:
                p = rng.choice(v["positions"])["name"]
                sides.append({"vertex": v["name"], "phase": "W", "position": p})
            else:
                t = rng.choice(v["paths"])["name"]
                sides.append({"vertex": v["name"], "phase": "M", "path": t})
        key = repr(sides)
        if key not in seen:
            seen.add(key)
            zones.append({"between": sides})
    return zones


def _default_choice_graph(data: dict[str, Any]) -> CellGraph:
    """The cell with every robot in its default order at its first positions (and the
    zones, links and compatible positions of that choice only)."""
    robots = []
    for robot in data["robots"]:
        vs = []
        names = [v["name"] for v in robot["vertices"]]
        for k, v in enumerate(robot["vertices"]):
            before = names[k - 1]
            paths = [
                p
                for p in v["paths"]
                if p["from"] == before and p["from_position"] == "p1" and p["to_position"] == "p1"
            ]
            vs.append({**v, "positions": v["positions"][:1], "paths": paths})
        robots.append({**robot, "vertices": vs})
    kept = {
        (v["name"], "path", p["name"]) for r in robots for v in r["vertices"] for p in v["paths"]
    } | {(v["name"], "position", "p1") for r in robots for v in r["vertices"]}
    zones = [
        z
        for z in data["collision_zones"]
        if all(
            (s["vertex"], "path" if "path" in s else "position", s.get("path", s.get("position")))
            in kept
            for s in z["between"]
        )
    ]
    compatible = [
        c for c in data["compatible_positions"] if all(s["position"] == "p1" for s in c["between"])
    ]
    fixed = Cell.model_validate(
        {**data, "robots": robots, "collision_zones": zones, "compatible_positions": compatible}
    )
    return build_graph(fixed)


def _shortest_cycle(graph: CellGraph, solver: str, name: str, seed: int) -> float:
    """Shortest collision-free cycle (s) of a graph with every zone, by the time MILP.

    Raises
    ------
    NoScheduleError
        If the graph has no collision-free schedule at any cycle time.
    """
    outcome = optimise_time(graph, graph.collision_zones, solver=solver, options=_EXACT)
    if outcome.cycle_time is None or not outcome.status.has_solution:
        raise NoScheduleError(
            f"seed {seed}: the default choice of {name!r} (each robot in its default order "
            "at its first positions) has no collision-free schedule at any cycle time, so it "
            "has no cycle time to dilate: no cell generated"
        )
    return float(outcome.cycle_time)


def _default_cycle_range(robot: dict[str, Any]) -> tuple[float, float]:
    """The shortest and longest cycle, s, of a robot's default choice on its own: the sums
    of its shortest movements and post-waits, and of its longest movements and stay limits
    (infinite if a vertex has none)."""
    names = [v["name"] for v in robot["vertices"]]
    shortest = longest = 0.0
    for k, v in enumerate(robot["vertices"]):
        movement = next(
            p["movement"]
            for p in v["paths"]
            if p["from"] == names[k - 1] and p["from_position"] == "p1" and p["to_position"] == "p1"
        )
        shortest += movement["min"] + v["post_wait"]
        stay = v["max_stay"]
        longest += movement["max"] + (math.inf if stay is None else stay)
    return shortest, longest


def _lift_short_robots(robots: list[dict[str, Any]]) -> None:
    """Lift the home stay limit of every robot whose default choice cannot last as long as
    another robot's shortest cycle (module docstring): without it the line has no common
    cycle time.  Draws no random numbers, so the rest of the cell is as before."""
    ranges = [_default_cycle_range(robot) for robot in robots]
    longest_shortest = max(shortest for shortest, _ in ranges)
    for robot, (_, longest) in zip(robots, ranges, strict=True):
        if longest < longest_shortest:
            robot["vertices"][-1]["max_stay"] = None


def _feasible_cycle(graph: CellGraph, fastest: float, dilatation: float, solver: str) -> float:
    """The cycle time, s: ``fastest * dilatation`` if ``graph`` has a collision-free schedule
    at it, else the first with one of ``fastest * (1 + (dilatation - 1) / 2**k)`` for
    k = 1..4, else ``fastest`` (the shortest cycle, which has one); each rounded to the
    microsecond.  Each try is a time MILP at a fixed cycle time stopped at its first
    solution (or its proof of infeasibility), without a time limit, so the result does not
    depend on the machine.
    """
    options = replace(_EXACT, relative_gap=1.0)  # any schedule will do
    factors = [dilatation, *(1.0 + (dilatation - 1.0) / 2**k for k in range(1, 5))]
    for factor in factors:
        cycle = round(fastest * factor, 6)
        found = fastest_at_cycle(graph, cycle, graph.collision_zones, solver, options)
        if found.status.has_solution:
            return cycle
    return fastest


def small(robots: int = 5) -> GeneratorParameters:
    """robocell's own 5-robot default set (``GeneratorParameters`` defaults, 5 robots)."""
    return replace(GeneratorParameters(), robots=robots)
