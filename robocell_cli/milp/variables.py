"""Decision variables of both MILPs, and the frame that tells the two domains apart.

The time MILP (thesis 3.1) lives in the transformed domain: every time variable is the
time-domain one multiplied by tau = 1/omega (S = s*tau, Dm = dm*tau, ...), a constant c
seconds becomes c*tau and omega becomes 1.  The energy MILP (3.2) lives in the time domain
at a fixed omega.  :class:`Frame` hides that difference, so each constraint family is
written once for both models.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from robocell_cli.cell.graph import WHOLE_PHASE, CellGraph, Choice, Resolution, Window
from robocell_cli.cell.model import Phase
from robocell_cli.milp.model import Expr, ExprLike, LinearModel, Var


@dataclass(frozen=True)
class Frame:
    """Time-domain (energy MILP, ``omega`` given) or transformed (time MILP, ``tau``)."""

    tau: Var | None = None
    omega: float | None = None

    def seconds(self, value: float) -> Expr:
        """A constant duration of ``value`` s: ``value*tau`` or ``value``."""
        if self.tau is not None:
            return self.tau * value
        return Expr.of(value)

    def cycles(self, count: ExprLike) -> Expr:
        """``count`` cycle times: ``count`` (transformed) or ``count*omega``."""
        if self.tau is not None:
            return Expr.of(count)
        assert self.omega is not None
        return Expr.of(count) * self.omega

    @property
    def period(self) -> float:
        """One cycle in frame units (1 transformed, omega in s): the bound on any wait."""
        return 1.0 if self.tau is not None else float(self.omega)  # type: ignore[arg-type]


@dataclass(frozen=True)
class VertexVariables:
    """Variables of one vertex (thesis: s or S, dn, dm, dw, dc; E in the energy MILP)."""

    start: Var
    prior_wait: Var
    movement: Var
    post_wait: Var
    complementary_wait: Var
    energy: Var | None = None

    def phase_interval(self, phase: Phase) -> tuple[Expr, Expr]:
        """The interval [a, b] of a phase as expressions (model notes: N, M, W)."""
        if phase == "N":
            return self.start - self.prior_wait, Expr.of(self.start)
        end_of_movement = self.start + self.movement
        if phase == "M":
            return Expr.of(self.start), end_of_movement
        return end_of_movement, end_of_movement + self.post_wait + self.complementary_wait

    def phase_part(self, phase: Phase, window: Window) -> tuple[Expr, Expr]:
        """The part ``[a + f_lo*(b - a), a + f_hi*(b - a)]`` of a phase's interval [a, b]
        (docs/model.md, eq. FC1); the whole interval for the whole-phase window."""
        a, b = self.phase_interval(phase)
        if window == WHOLE_PHASE:
            return a, b
        length = b - a
        return a + length * window[0], a + length * window[1]

    @property
    def finish(self) -> Expr:
        """End of the vertex: movement, post-wait and complementary wait."""
        return self.start + self.movement + self.post_wait + self.complementary_wait


@dataclass
class ScheduleVariables:
    """All variables of a model, indexed by graph vertex and by resolution."""

    vertices: list[VertexVariables]
    order: dict[Resolution, Var]
    """x_k per collision resolution (binary anchored; integer shift in free cycles)."""
    choices: ChoiceVariables = field(default_factory=lambda: ChoiceVariables())
    """The selections of positions and paths (the constant 1 for a vertex's only one),
    created with the other variables, and the idle modes' picks."""


@dataclass
class ChoiceVariables:
    """Selection variables; a vertex with one position or path has the constant 1."""

    position: dict[tuple[int, int], Expr] = field(default_factory=dict)
    """(vertex, position) -> x_iq."""
    path: dict[tuple[int, int], Expr] = field(default_factory=dict)
    """(vertex, path) -> y_it."""
    binaries: dict[tuple[str, int, int], Var] = field(default_factory=dict)
    """The binary behind each non-constant selection, by (kind, vertex, index)."""
    idle: dict[tuple[int, int, str], tuple[Var, Var]] = field(default_factory=dict)
    """(vertex, position, mode) -> (pick binary, time in the mode), energy MILP, where a
    stay has modes."""
    base_mode: dict[tuple[int, int], str] = field(default_factory=dict)
    """(vertex, position) -> the idle mode used when no binary picks another (A13), where
    a stay has modes."""

    def selected(self, index: int, choice: Choice) -> Expr:
        """The selection expression of a zone side's alternative (1 for none)."""
        if not choice:
            return Expr.of(1.0)
        kind, k = choice
        table = self.position if kind == "position" else self.path
        return table[(index, k)]


def _select(
    model: LinearModel, xs: ChoiceVariables, kind: str, index: int, count: int, tag: str
) -> list[Expr]:
    if count == 1:
        return [Expr.of(1.0)]
    out = []
    for k in range(count):
        var = model.add_var(f"{kind}[{tag},{k}]", 0.0, 1.0, integer=True)
        xs.binaries[(kind, index, k)] = var
        out.append(Expr.of(var))
    return out


def add_choice_variables(model: LinearModel, graph: CellGraph) -> ChoiceVariables:
    """x_iq in {0, 1} per position and y_it in {0, 1} per path of every real vertex: a
    binary where it has several, the constant 1 for its only one (no variable)."""
    xs = ChoiceVariables()
    for robot in graph.robots:
        for i in robot.vertices:
            v = graph.vertices[i]
            for q, e in enumerate(_select(model, xs, "position", i, len(v.positions), v.name)):
                xs.position[(i, q)] = e
            for t, e in enumerate(_select(model, xs, "path", i, len(v.paths), v.name)):
                xs.path[(i, t)] = e
    return xs


def add_schedule_variables(
    model: LinearModel, graph: CellGraph, frame: Frame, with_energy: bool
) -> ScheduleVariables:
    """Create s, dn, dm, dw, dc (and E) for every vertex, bounded within one or two cycles.

    Tight bounds keep the big-M relaxation strong: waits and durations fit in one cycle;
    starts lie in one cycle when anchored (3.23/3.47); with free cycle starts in
    [-K*omega, K*omega] (K = graph.shift_cycles) they lie in [-K*omega, (K+1)*omega].
    """
    period = frame.period
    start_lb = 0.0 if graph.anchored else -graph.shift_cycles * period
    start_ub = period if graph.anchored else (graph.shift_cycles + 1) * period
    out = []
    for v in graph.vertices:
        tag = v.name
        fixed_zero = {"movement", "complementary_wait", "prior_wait"} if v.is_dummy else set()

        def var(
            kind: str, ub: float, lb: float = 0.0, tag: str = tag, fixed: set[str] = fixed_zero
        ) -> Var:
            if kind in fixed:
                lb = ub = 0.0
            return model.add_var(f"{kind}[{tag}]", lb, ub)

        energy = None
        if with_energy and not v.is_dummy:
            energy = model.add_var(f"energy[{tag}]", 0.0, energy=True)
        out.append(
            VertexVariables(
                start=var("start", start_ub, start_lb),
                prior_wait=var("prior_wait", period),
                movement=var("movement", period),
                post_wait=var("post_wait", period),
                complementary_wait=var("complementary_wait", period),
                energy=energy,
            )
        )
    # the selections come with the schedule's variables, before any order variable
    return ScheduleVariables(out, {}, choices=add_choice_variables(model, graph))


def add_order_variable(
    model: LinearModel, graph: CellGraph, variables: ScheduleVariables, res: Resolution
) -> Var:
    """x_k of a resolution: binary when anchored (3.24); an integer shift when free.

    Free cycle starts put phase starts in [-K*omega, (K+1)*omega], so two of them differ by
    less than (2K+1)*omega and the shift that separates them lies in [-(2K+1), 2K+2].
    """
    name = f"order[{graph.describe(res)}]"
    if graph.anchored:
        var = model.add_var(name, 0.0, 1.0, integer=True)
    else:
        span = 2 * graph.shift_cycles + 1
        var = model.add_var(name, float(-span), float(span + 1), integer=True)
    variables.order[res] = var
    return var


def resolution_parts(
    variables: ScheduleVariables, res: Resolution
) -> tuple[tuple[Expr, Expr], tuple[Expr, Expr]]:
    """The two intervals a resolution keeps apart: each side's phase, or the part of it in
    its window (:meth:`VertexVariables.phase_part`)."""
    first = variables.vertices[res.first].phase_part(res.first_phase, res.first_window)
    second = variables.vertices[res.second].phase_part(res.second_phase, res.second_window)
    return first, second
