"""Energy sources: per-vertex energy profiles and waiting powers for the energy MILP.

The ``measured`` source takes each vertex's profile from the cell: its Laurent polynomial
(``energy_profile``) if given, else a least-squares fit (``profile_degrees``) to its measured
samples.  Either is made convex on [dm_min, dm_max] (lower convex envelope, with a warning,
where the polynomial is not) and linearised by tangents within a tolerance.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from robocell_cli.cell.graph import CellGraph, GraphPath, GraphVertex
from robocell_cli.cell.model import Cell, Path, Vertex
from robocell_cli.energy.laurent import FitResult, LaurentPolynomial, fit_laurent
from robocell_cli.energy.profiles import (
    DEFAULT_TOLERANCE_FRACTION,
    Cut,
    EnergyProfile,
    default_tolerance,
    make_profile,
)
from robocell_cli.energy.speed_map import SpeedDurationMap
from robocell_cli.errors import EnergyDataError as EnergyDataError


@dataclass(frozen=True)
class PathEnergy:
    """Energy of one movement into a vertex (its one movement, or one of its alternative
    paths): its convex profile and tangents, and P_N of a prior wait before it."""

    index: int
    label: str
    profile: EnergyProfile
    cuts: tuple[Cut, ...]
    linearisation_error: float
    source: str
    power_before: float
    """P_N, W: the power of a prior wait when the vertex is entered by this path (the
    vertex's ``wait_power.before``, else the power at the position the path leaves)."""
    fit: FitResult | None = None


@dataclass(frozen=True)
class VertexEnergy:
    """What the energy MILP knows of one vertex's energy.

    Every vertex has at least one movement into it and at least one position to wait at:
    its one path and position (the thesis's vertex), or each of its alternatives.  A
    waiting price is energy data like a profile (the estimator estimates it), so every
    power the MILP, the checker and the plots price a wait with is here.

    Attributes
    ----------
    index, name
        Graph vertex.
    paths
        Per path into the vertex, its profile E(dm) (J over s), tangents (eq. 3.37), where
        they come from and P_N of a prior wait before it (:class:`PathEnergy`).
    position_powers
        P_W, W, per position of the vertex (the graph's positions, in order): the power
        while waiting there with motors on.
    """

    index: int
    name: str
    paths: tuple[PathEnergy, ...]
    position_powers: tuple[float, ...]

    def __post_init__(self) -> None:
        if not self.paths:
            raise ValueError(f"vertex {self.name!r}: energy data needs at least one path")
        if not self.position_powers:
            raise ValueError(f"vertex {self.name!r}: energy data needs at least one position")

    @classmethod
    def single(
        cls,
        index: int,
        name: str,
        profile: EnergyProfile,
        cuts: Sequence[Cut],
        power_before: float,
        power_after: float,
        source: str,
        fit: FitResult | None = None,
    ) -> VertexEnergy:
        """A vertex with one movement into it and one position (the thesis's vertex)."""
        path = PathEnergy(
            0,
            "",
            profile,
            tuple(cuts),
            profile.linearisation_error(cuts),
            source,
            power_before,
            fit,
        )
        return cls(index, name, (path,), (power_after,))

    @property
    def power_before(self) -> float:
        """P_N, W, of a vertex whose paths share it (``ValueError`` where it depends on the
        path chosen)."""
        prices = {p.power_before for p in self.paths}
        if len(prices) != 1:
            raise ValueError(
                f"vertex {self.name!r}: its prior wait's power depends on the path chosen "
                "(paths[path].power_before)"
            )
        return prices.pop()

    @property
    def power_after(self) -> float:
        """P_W, W, of a vertex with one position (``ValueError`` with several)."""
        if len(self.position_powers) != 1:
            raise ValueError(
                f"vertex {self.name!r} has {len(self.position_powers)} positions: take the "
                "chosen one (position_powers[position])"
            )
        return self.position_powers[0]

    def _only(self) -> PathEnergy:
        if len(self.paths) != 1:
            raise ValueError(
                f"vertex {self.name!r} has {len(self.paths)} paths: take the chosen one "
                "(movement_profile(path), paths[path])"
            )
        return self.paths[0]

    @property
    def profile(self) -> EnergyProfile:
        """The profile of the vertex's one movement (``ValueError`` with several paths)."""
        return self._only().profile

    @property
    def cuts(self) -> tuple[Cut, ...]:
        """The tangents of the vertex's one movement (``ValueError`` with several paths)."""
        return self._only().cuts

    @property
    def source(self) -> str:
        """``profile``, ``fit`` or ``estimator``; ``mixed`` when its paths' differ."""
        sources = {p.source for p in self.paths}
        return sources.pop() if len(sources) == 1 else "mixed"

    @property
    def fit(self) -> FitResult | None:
        """The least-squares fit of the vertex's one movement, if fitted."""
        return self.paths[0].fit if len(self.paths) == 1 else None

    @property
    def linearisation_error(self) -> float:
        """The largest over its paths of profile minus the cuts' maximum, J."""
        return max(p.linearisation_error for p in self.paths)

    def movement_profile(self, path: int | None = None) -> EnergyProfile:
        """The profile of the chosen ``path`` (index; ``None``: the vertex's one movement)."""
        return self.paths[path].profile if path is not None else self.profile


def vertex_polynomial(
    cell: Cell, vertex: Vertex | Path, name: str | None = None, path: str | None = None
) -> tuple[LaurentPolynomial, FitResult | None]:
    """The energy polynomial of a vertex (or of its ``path``, by label): given, or fitted
    to its samples; a problem names the vertex and the path."""
    name = name or (vertex.name if isinstance(vertex, Vertex) else None) or "?"
    subject = f"vertex {name!r}" + (f" path {path!r}" if path is not None else "")
    if vertex.energy_profile is not None:
        return LaurentPolynomial(dict(vertex.energy_profile)), None
    samples = [s for s in vertex.samples or [] if s.energy is not None]
    if not samples:
        raise EnergyDataError([f"{subject}: no energy_profile and no samples with energy"])
    degrees = tuple(cell.profile_degrees)
    if len(samples) < len(degrees):
        raise EnergyDataError(
            [
                f"{subject}: {len(samples)} energy samples cannot fit "
                f"{len(degrees)} coefficients (degrees {list(degrees)})"
            ]
        )
    energies = [float(s.energy) for s in samples if s.energy is not None]
    fit = fit_laurent([s.duration for s in samples], energies, degrees)
    return fit.polynomial, fit


def measured_energy(
    graph: CellGraph, tolerance_fraction: float = DEFAULT_TOLERANCE_FRACTION
) -> dict[int, VertexEnergy]:
    """Energy of every real vertex from the cell's profiles or samples.

    Raises
    ------
    EnergyDataError
        Listing every vertex without an energy profile, samples with energy or waiting
        powers.
    """
    problems: list[str] = []
    out: dict[int, VertexEnergy] = {}
    for gv in graph.real_vertices:
        # every vertex and every path is checked, so that one error lists them all
        power = _power_problems(graph, gv)
        try:
            energy = _vertex_energy(graph, gv, tolerance_fraction)
        except EnergyDataError as exc:
            problems.extend(power + exc.problems)
            continue
        problems.extend(power)
        if not problems:
            out[gv.index] = energy
    if problems:
        raise EnergyDataError(problems)
    return out


def _power_problems(graph: CellGraph, gv: GraphVertex) -> list[str]:
    """What the waiting prices of ``gv`` lack: a vertex of a robot that does not choose
    needs its ``wait_power``, one that chooses a power at each position (and where its
    prior wait is spent)."""
    if not gv.chooses:
        if gv.power_before is None or gv.power_after is None:
            return [f"vertex {gv.name!r}: no wait_power {{before, after}} (W)"]
        return []
    missing = [p.name for p in gv.positions if p.power is None]
    if missing:
        return [f"vertex {gv.name!r}: no waiting power (W) at positions {missing}"]
    if gv.prior_wait and gv.power_before is None:
        tails = {(p.tail, p.tail_position) for p in gv.paths}
        if any(graph.vertices[t].positions[q].power is None for t, q in tails):
            return [f"vertex {gv.name!r}: no power for a prior wait (W)"]
    return []


def _vertex_energy(graph: CellGraph, gv: GraphVertex, tolerance_fraction: float) -> VertexEnergy:
    """One profile and tangent family per path into ``gv`` (its one movement's when it
    declares none), its P_N per path and P_W per position."""
    cell = graph.cell
    vertex = cell.find_vertex(gv.name)
    paths = []
    problems: list[str] = []
    for gp in gv.paths:
        data: Vertex | Path = vertex if vertex.paths is None else vertex.paths[gp.index]
        try:
            polynomial, fit = vertex_polynomial(
                cell, data, gv.name, None if vertex.paths is None else gp.label
            )
        except EnergyDataError as exc:
            problems.extend(exc.problems)
            continue
        label = gv.name if vertex.paths is None else f"{gv.name} path {gp.label}"
        profile = make_profile(polynomial, (gp.dm_min, gp.dm_max), name=label)
        tolerance = default_tolerance(profile, tolerance_fraction)
        cuts = profile.tangent_cuts(tolerance)
        paths.append(
            PathEnergy(
                gp.index,
                gp.label,
                profile,
                tuple(cuts),
                profile.linearisation_error(cuts),
                "fit" if fit else "profile",
                prior_wait_power(graph, gv, gp),
                fit,
            )
        )
    if problems:
        raise EnergyDataError(problems)
    return VertexEnergy(
        index=gv.index,
        name=gv.name,
        paths=tuple(paths),
        position_powers=tuple(float(p.power or 0.0) for p in gv.positions),
    )


def prior_wait_power(graph: CellGraph, gv: GraphVertex, path: GraphPath) -> float:
    """P_N of ``gv`` entered by ``path``, W: the vertex's ``wait_power.before`` if given,
    else the power at the position the path leaves (the robot waits there)."""
    if gv.power_before is not None:
        return float(gv.power_before)
    return float(graph.vertices[path.tail].positions[path.tail_position].power or 0.0)


def speed_map(cell: Cell, vertex: Vertex | Path) -> SpeedDurationMap | None:
    """Joint-speed limit <-> duration of a vertex (or of one of its paths).

    From its samples when it has two or more; otherwise from its duration bounds at the
    cell's speed limits (two points, linear in 1/speed).  ``None`` for a fixed duration.
    """
    if vertex.samples and len(vertex.samples) >= 2:
        return SpeedDurationMap(
            [s.speed for s in vertex.samples], [s.duration for s in vertex.samples]
        )
    dm_min, dm_max = cell.duration_bounds(vertex)
    if dm_min >= dm_max or cell.speed_limits.min >= cell.speed_limits.max:
        return None
    return SpeedDurationMap([cell.speed_limits.max, cell.speed_limits.min], [dm_min, dm_max])


MOTORS_ON = "motors-on"
"""Name of the default idle state: motors on, drawing the vertex's P_W."""


@dataclass(frozen=True)
class IdleOption:
    """A way to spend a vertex's post-wait and complementary wait: mode, minimum time, W."""

    mode: str
    min_idle: float
    power: float


def idle_options(
    graph: CellGraph, energy: Mapping[int, VertexEnergy]
) -> dict[tuple[int, int], list[IdleOption]]:
    """Idle modes each (vertex, position) may spend its W phase in, motors-on first.

    Only robots that declare ``idle_modes`` appear, and only where a mode is allowed.
    Motors on draws the position's P_W by ``energy``; a mode's power is the robot's
    default, overridden by the vertex's ``idle_power`` and then by the position's; ``null``
    forbids the mode there.  A vertex without declared positions has its one position 0.
    """
    cell = graph.cell
    out: dict[tuple[int, int], list[IdleOption]] = {}
    for robot_cycle, robot in zip(graph.robots, cell.robots, strict=True):
        if not robot.idle_modes:
            continue
        for i, vertex in zip(robot_cycle.vertices, robot.vertices, strict=True):
            for q, motors_on in enumerate(energy[i].position_powers):
                position = vertex.positions[q] if vertex.positions else None
                options = [IdleOption(MOTORS_ON, 0.0, motors_on)]
                for mode in robot.idle_modes:
                    power = robot.idle_mode_power(vertex, mode.name, position)
                    if power is not None:
                        options.append(IdleOption(mode.name, mode.min_idle, float(power)))
                if len(options) > 1:
                    out[(i, q)] = options
    return out


def idle_option(options: list[IdleOption], mode: str | None) -> IdleOption:
    """The option called ``mode`` (motors-on for ``None``); ``KeyError`` if not allowed."""
    name = mode or MOTORS_ON
    for option in options:
        if option.mode == name:
            return option
    raise KeyError(f"idle mode {name!r} is not allowed here; allowed: {[o.mode for o in options]}")


def try_measured_energy(graph: CellGraph) -> dict[int, VertexEnergy] | None:
    """:func:`measured_energy` at the default tolerance, or ``None`` without energy data."""
    try:
        return measured_energy(graph)
    except EnergyDataError:
        return None


@dataclass(frozen=True)
class EnergyModel:
    """The energy data an optimisation uses, for the graph it was derived from.

    What the energy MILP optimises with, and what its result's energy is evaluated,
    checked and plotted with: per real vertex of the graph its convex profile, tangent
    cuts and waiting powers P_N, P_W (:class:`VertexEnergy`).

    Attributes
    ----------
    source
        ``measured`` (the cell's profiles or samples, :func:`measured_energy`) or
        ``estimator`` (estimated profiles, thesis 4.8; entity vertices keep the cell's).
    vertices
        Graph vertex index -> :class:`VertexEnergy`.
    """

    source: str
    vertices: dict[int, VertexEnergy]

    @classmethod
    def measured(cls, graph: CellGraph) -> EnergyModel:
        """The measured model of ``graph``; :class:`EnergyDataError` naming what is missing."""
        return cls("measured", measured_energy(graph))

    @classmethod
    def try_measured(cls, graph: CellGraph) -> EnergyModel | None:
        """The measured model of ``graph``, or ``None`` when the cell lacks energy data."""
        vertices = try_measured_energy(graph)
        return None if vertices is None else cls("measured", vertices)


EnergySource = Callable[[Cell], EnergyModel]
"""Computes an energy model of ``build_graph(cell)`` (e.g. estimated profiles, variant E2)."""
