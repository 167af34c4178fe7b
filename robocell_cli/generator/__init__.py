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

All randomness comes from one ``random.Random(seed)``: the same parameters and seed give
the same cell.
"""

from __future__ import annotations

import itertools
import random
from dataclasses import dataclass, replace
from typing import Any

from robocell_cli.cell.graph import CellGraph, build_graph
from robocell_cli.cell.model import Cell
from robocell_cli.milp.backends import SolveOptions
from robocell_cli.solve.optimise import fastest_at_cycle, optimise_time

Range = tuple[float, float]

_EXACT = SolveOptions(time_limit=None, threads=1)
"""The generator's solves: no time limit (a limit would make the cell depend on the
machine's load), one thread (deterministic)."""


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
        if not 2 <= self.robots <= 12:
            raise ValueError(f"robots must be in 2..12, got {self.robots}")
        if len(self.mode_power) != len(self.mode_min_idle) or not self.mode_power:
            raise ValueError("give a power and a minimal idle range for every power mode")
        if len(self.energy_coefficients) != len(self.degrees):
            raise ValueError("give one coefficient range per degree")


def parse_cfg(text: str) -> GeneratorParameters:
    """Parameters from a generator ``.cfg`` text (``#`` comments, one value group a line).

    The groups, in order: robots; mode powers; mode minimal idle times; movement minimal
    duration and prolongation; energy coefficients; degree range; static minimal duration
    and prolongation; points per static activity; serial sequences; sequence length;
    vertex degree (not used: the order graph follows from the sequences); table-handover
    probability; robot-handover probability; collisions; dilatation.

    Raises
    ------
    ValueError
        If a group is missing or not numeric.
    """
    groups = []
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if line:
            groups.append([float(x) for x in line.split()])
    if len(groups) < 15:
        raise ValueError(f"expected 15 parameter lines, got {len(groups)}")

    def pairs(values: list[float]) -> tuple[Range, ...]:
        if len(values) % 2:
            raise ValueError(f"expected (low, high) pairs, got {values}")
        return tuple((values[k], values[k + 1]) for k in range(0, len(values), 2))

    lo_deg, hi_deg = int(groups[5][0]), int(groups[5][1])
    degrees = tuple(range(lo_deg, hi_deg + 1))
    modes = pairs(groups[1])
    return GeneratorParameters(
        robots=int(groups[0][0]),
        mode_power=modes,
        mode_min_idle=pairs(groups[2]),
        movement_min=(groups[3][0], groups[3][1]),
        movement_prolongation=(groups[3][2], groups[3][3]),
        energy_coefficients=pairs(groups[4]),
        degrees=degrees,
        static_min=(groups[6][0], groups[6][1]),
        static_prolongation=(groups[6][2], groups[6][3]),
        points=(groups[7][0], groups[7][1]),
        sequences=(groups[8][0], groups[8][1]),
        sequence_length=(groups[9][0], groups[9][1]),
        collisions=(groups[13][0], groups[13][1]),
        dilatation=(groups[14][0], groups[14][1]),
        idle_modes=(0, len(modes) - 1),
    )


def _uniform(rng: random.Random, r: Range) -> float:
    return round(rng.uniform(r[0], r[1]), 6)


def _integer(rng: random.Random, r: Range) -> int:
    return rng.randint(int(r[0]), int(r[1]))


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
        Cell name (default ``generated-R<robots>-<seed>``).
    solver
        MILP backend for the default choice's shortest cycle (sets the cycle time).
    """
    rng = random.Random(seed)
    name = name or f"generated-R{params.robots}-{seed}"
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
    fastest = _shortest_cycle(fixed, solver, data["name"])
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


def _shortest_cycle(graph: CellGraph, solver: str, name: str) -> float:
    """Shortest collision-free cycle (s) of a graph with every zone, by the time MILP."""
    outcome = optimise_time(graph, graph.collision_zones, solver=solver, options=_EXACT)
    if outcome.cycle_time is None or not outcome.status.has_solution:
        raise RuntimeError(f"the default choice of {name!r} has no schedule")
    return float(outcome.cycle_time)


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
