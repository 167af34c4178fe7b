"""Constraint families of both MILPs, one function each, written once for both domains.

Each docstring names the thesis's equations: the time MILP's (transformed domain, 3.2-3.22)
and the energy MILP's (time domain, 3.28-3.46).  ``frame.seconds(c)`` is ``tau*c`` in the
time MILP and ``c`` in the energy MILP; ``frame.cycles(k)`` is ``k`` or ``k*omega``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

from robocell_cli.cell.graph import (
    CellGraph,
    GraphLink,
    GraphVertex,
    Resolution,
    RobotCycle,
    canonical_cuts,
)
from robocell_cli.milp.model import Expr, LinearModel, Var, total
from robocell_cli.milp.variables import (
    ChoiceVariables,
    Frame,
    ScheduleVariables,
    VertexVariables,
    add_order_variable,
    resolution_parts,
)


class TangentCut(Protocol):
    """A lower-bounding line of an energy profile: E >= offset + slope*dm (J, J/s)."""

    @property
    def slope(self) -> float: ...

    @property
    def offset(self) -> float: ...


def robot_chains(model: LinearModel, graph: CellGraph, xs: ScheduleVariables, frame: Frame) -> None:
    """Each robot's vertices follow each other without gaps, in its order or the chosen one.

    A robot with a fixed order (the thesis's): (3.2)/(3.28) ``s_i + dm_i + dw_i + dc_i =
    s_j - dn_j + h_ij*omega`` for every edge; from a dummy, whose movement and complementary
    wait are fixed at 0, the same equation is (3.4)/(3.30) ``s_i + dw_i = s_j - dn_j``,
    which covers (3.3)/(3.29) with ``dw_i = 0``.  The closing edge (h = 1) returns to the
    robot's dummy one cycle later.  A robot that chooses its order (alternative paths from
    several predecessors, Bukata et al.) follows its chosen successions instead,
    (A6)-(A9) (:func:`_chosen_order`).
    """
    for robot in graph.robots:
        if robot.alternative:
            _chosen_order(model, graph, xs, robot, frame)
            continue
        for edge in graph.edges:
            if graph.vertices[edge.tail].robot != robot.index:
                continue
            tail, head = xs.vertices[edge.tail], xs.vertices[edge.head]
            model.add_eq(
                f"chain[{graph.vertices[edge.tail].name}->{graph.vertices[edge.head].name}]",
                tail.finish,
                head.start - head.prior_wait + frame.cycles(edge.height),
            )


def _shortest_stay(graph: CellGraph, index: int) -> float:
    """The least time a vertex takes, s: its fastest path plus its minimal post-wait."""
    v = graph.vertices[index]
    fastest = min((p.dm_min for p in v.paths), default=v.dm_min)
    return fastest + (0.0 if v.is_entity else v.dw_min)


def _chosen_order(
    model: LinearModel,
    graph: CellGraph,
    xs: ScheduleVariables,
    robot: RobotCycle,
    frame: Frame,
) -> None:
    """The robot's cycle follows the chosen successions, without gaps.

    With d the robot's dummy, c its closing (last) vertex, ``F_j = S_j + Dm_j + Dw_j + Dc_j``
    and, in s (``tau*`` in the time MILP), ``after_j`` = c's shortest stay for j != c (c comes
    later; 0 for c) and ``before_i`` = 0 if i may follow c, else the shortest stay of its
    possible predecessors:

    (A6) ``F_j <= S_i - Dn_i + (Omega - after_j - before_i)*(1 - w_ji)`` for every allowed
    succession (j, i) with j != c;
    (A7) ``F_c = S_d + Omega`` (the closing edge, h = 1);
    (A8) ``Dw_d + sum_i (Dn_i + Dm_i + Dw_i + Dc_i) = Omega``: the phases fill the cycle, so
    every chosen (A6) holds with equality;
    (A9) ``S_d + Dw_d + before_i <= S_i - Dn_i`` and ``F_i <= S_d + Omega - after_i``:
    every vertex lies in its robot's cycle.  (A9) makes the big-M of (A6) valid and is
    itself the succession from c (the dummy, whose W phase comes first, stands for c).
    Time grows along chosen successions (dm_min > 0), so no sub-cycle can be chosen.
    """
    choices = xs.choices
    d = xs.vertices[robot.dummy]
    closing = robot.vertices[-1]
    name = robot.name
    after = {i: 0.0 if i == closing else _shortest_stay(graph, closing) for i in robot.vertices}
    before = {}
    for i in robot.vertices:
        tails = {p.tail for p in graph.vertices[i].paths}
        before[i] = 0.0 if closing in tails else min(_shortest_stay(graph, j) for j in tails)
    durations = Expr.of(d.post_wait)
    for i in robot.vertices:
        x = xs.vertices[i]
        durations = durations + x.prior_wait + x.movement + x.post_wait
        durations = durations + x.complementary_wait
        vn = graph.vertices[i].name
        model.add_le(
            f"in_cycle_start[{vn}]",
            d.start + d.post_wait + frame.seconds(before[i]),
            x.start - x.prior_wait,
        )
        model.add_le(
            f"in_cycle_end[{vn}]",
            x.finish + frame.seconds(after[i]),
            d.start + frame.cycles(1),
        )
    model.add_eq(f"cycle_filled[{name}]", durations, frame.cycles(1))
    model.add_eq(f"closing[{name}]", xs.vertices[closing].finish, d.start + frame.cycles(1))
    for (j, i), w in successions(graph, robot, choices).items():
        if j == closing:
            continue  # (A9)
        head = xs.vertices[i]
        unchosen = Expr.of(1.0) - w
        # (Omega - after_j - before_i)*(1 - w) is linear only at a fixed omega (energy
        # MILP); the time MILP keeps Omega*(1 - w), its tau*(after + before) not a constant
        if frame.omega is not None:
            big_m = unchosen * max(0.0, frame.omega - after[j] - before[i])
        else:
            big_m = frame.cycles(unchosen)
        model.add_le(
            f"succession[{graph.vertices[j].name}->{graph.vertices[i].name}]",
            xs.vertices[j].finish,
            head.start - head.prior_wait + big_m,
        )


def successions(
    graph: CellGraph, robot: RobotCycle, choices: ChoiceVariables
) -> dict[tuple[int, int], Expr]:
    """w_ji = sum_{t in paths(i), tail(t) = j} y_it for each allowed succession (j, i)."""
    out: dict[tuple[int, int], Expr] = {}
    for i in robot.vertices:
        for p in graph.vertices[i].paths:
            key = (p.tail, i)
            out[key] = out.get(key, Expr()) + choices.path[(i, p.index)]
    return out


def duration_bounds(
    model: LinearModel, graph: CellGraph, xs: ScheduleVariables, frame: Frame
) -> None:
    """Movement durations within their bounds, one rule for one movement and for k paths.

    (3.5) ``tau*dm_min <= Dm_i <= tau*dm_max`` / (3.31) ``dm_min <= dm_i <= dm_max``, with a
    vertex's k paths' envelope as its bounds.  With k > 1 paths the time MILP (transformed
    domain) adds the chosen path's own (A10) ``Dm_i >= tau*dm_min_t - tau_max*dm_min_t*(1 -
    y_it)`` and ``Dm_i <= tau*dm_max_t + (1 - y_it)`` (Dm_i <= 1 in transformed units):
    exact for the chosen path, void for the others; the energy MILP bounds each path's
    share instead (A11, :func:`energy_tangents`).
    """
    tau = frame.tau
    tau_upper = model.variables[tau.index].ub if tau is not None else 0.0
    for v in graph.real_vertices:
        dm = xs.vertices[v.index].movement
        model.add_le(f"duration_min[{v.name}]", frame.seconds(v.dm_min), dm)
        model.add_le(f"duration_max[{v.name}]", dm, frame.seconds(v.dm_max))
    if tau is None:
        return
    for v in graph.real_vertices:
        if len(v.paths) <= 1:
            continue  # the envelope is this movement's own bound
        dm = xs.vertices[v.index].movement
        for p in v.paths:
            unchosen = Expr.of(1.0) - xs.choices.path[(v.index, p.index)]
            model.add_le(
                f"path_min[{v.name},{p.index}]",
                tau * p.dm_min - unchosen * (tau_upper * p.dm_min),
                dm,
            )
            model.add_le(f"path_max[{v.name},{p.index}]", dm, tau * p.dm_max + unchosen)


def minimal_post_waits(
    model: LinearModel, graph: CellGraph, xs: ScheduleVariables, frame: Frame
) -> None:
    """Post-waits at least their minimum; entities and free-cycle dummies have none.

    (3.6) ``tau*dw_min <= Dw_i`` / (3.32) ``dw_min <= dw_i``.  Non-robotic entities cannot
    have a post-wait (section 3.1.3), so theirs is 0; in free-phase cycles a dummy's
    post-wait is 0 as well, since the cycle start itself may move.
    """
    for v in graph.vertices:
        dw = xs.vertices[v.index].post_wait
        if (v.is_entity and not v.is_dummy) or (v.is_dummy and not graph.anchored):
            model.add_eq(f"no_post_wait[{v.name}]", dw, 0.0)
        elif v.dw_min > 0:
            model.add_le(f"post_wait_min[{v.name}]", frame.seconds(v.dw_min), dw)


def prior_waits(model: LinearModel, graph: CellGraph, xs: ScheduleVariables) -> None:
    """No prior wait where none is allowed: (3.7) ``Dn_i = 0`` / (3.33) ``dn_i = 0``."""
    for v in graph.real_vertices:
        if not v.prior_wait:
            model.add_eq(f"no_prior_wait[{v.name}]", xs.vertices[v.index].prior_wait, 0.0)


def dummy_starts(model: LinearModel, graph: CellGraph, xs: ScheduleVariables, frame: Frame) -> None:
    """Where each robot's cycle starts.

    Anchored (thesis): (3.8) ``S_i = 0`` / (3.34) ``s_i = 0`` for every dummy.
    Free phase (beyond the thesis): the first robot's cycle starts at 0 and every other
    robot's anywhere in ``[-K*omega, K*omega]`` (K = graph.shift_cycles), so cycles may be
    shifted against each other by any amount a lag's height does not already express.
    """
    for robot in graph.robots:
        start = xs.vertices[robot.dummy].start
        if graph.anchored or robot.index == 0:
            model.add_eq(f"dummy_start[{robot.name}]", start, 0.0)
        else:
            model.add_le(f"dummy_start_max[{robot.name}]", start, frame.cycles(graph.shift_cycles))
            model.add_le(f"dummy_start_min[{robot.name}]", frame.cycles(-graph.shift_cycles), start)


def _event(xs: VertexVariables, which: str) -> Expr:
    if which == "start":
        return Expr.of(xs.start)
    if which == "end":
        return xs.start + xs.movement
    return xs.finish  # "leave": the end of the W phase


def links(model: LinearModel, graph: CellGraph, xs: ScheduleVariables, frame: Frame) -> None:
    """Precedences between vertices of different robots, with offset and height.

    ``finish_to_start`` from a robotic vertex: (3.9)
    ``S_i + Dm_i + Dw_i <= S_j - Dn_j - tau*o_ij`` / (3.35); from an entity vertex, which
    has no post-wait: (3.10)/(3.36) ``s_i + dm_i <= s_j - dn_j - o_ij``.  A height h shifts
    i's vertex h cycles earlier: ``+ h*omega`` on the right (model notes).
    Event links (``start_to_start`` ...): ``event_j >= event_i + o_ij - h*omega`` where an
    event is the start or the end of a movement (the Bukata datasets' time lags).
    """
    for k, link in enumerate(graph.links):
        tail, head = xs.vertices[link.tail], xs.vertices[link.head]
        name = f"link[{k}:{graph.vertices[link.tail].name}->{graph.vertices[link.head].name}]"
        if link.type == "finish_to_start":
            finished = tail.start + tail.movement
            if not link.tail_is_entity:
                finished = finished + tail.post_wait
            model.add_le(
                name,
                finished + frame.seconds(link.offset),
                head.start - head.prior_wait + frame.cycles(link.height),
            )
        else:
            tail_event, head_event = _link_events(link)
            model.add_le(
                name,
                _event(tail, tail_event) + frame.seconds(link.offset),
                _event(head, head_event) + frame.cycles(link.height),
            )


def _link_events(link: GraphLink) -> tuple[str, str]:
    first, _, second = link.type.partition("_to_")
    return first, second


def stay_limits(model: LinearModel, graph: CellGraph, xs: ScheduleVariables, frame: Frame) -> None:
    """Upper bound on the time a robot stays after a movement (beyond the thesis).

    ``dw_i + dc_i <= max_stay_i``: a Bukata static activity's maximal duration.
    """
    for v in graph.real_vertices:
        if v.max_stay is not None:
            x = xs.vertices[v.index]
            model.add_le(
                f"max_stay[{v.name}]",
                x.post_wait + x.complementary_wait,
                frame.seconds(v.max_stay),
            )


def collision_resolutions(
    model: LinearModel,
    graph: CellGraph,
    xs: ScheduleVariables,
    frame: Frame,
    resolutions: Iterable[Resolution],
    big_m: float,
) -> None:
    """The two phases of each resolution do not overlap, cyclically, with gap epsilon.

    One rule covers all nine phase pairs (3.14)-(3.22) / (3.38)-(3.46): with [a_i, b_i] and
    [a_j, b_j] the phase intervals and x_k the order variable,
    ``b_i <= a_j + x_k*omega - eps`` and ``b_j <= a_i + (1 - x_k)*omega - eps``.
    (The thesis's printed (3.19)/(3.43) ``D_j`` means ``Dm_j`` and (3.22)/(3.46) ``D_i``
    means ``Dm_i``; the rule gets both right by construction.)  The big-M is omega itself,
    which is exact for cyclic schedules whose phase starts lie within one cycle of each
    other (anchored cycles).  In free-phase cycles starts span several cycles, so x_k is an
    integer shift wide enough for any two of them, which keeps the disjunction exact.

    A side may name an alternative (a position or path, Bukata et al.): the rows then bind
    only when both sides' alternatives are chosen, (A17) ``+ M*r`` on both right-hand sides
    with ``r = 2 - c_i - c_j`` (c a side's selection, the constant 1 for a side without one,
    so r = 0 and the thesis's rows above are exactly what a plain side gets) and ``M`` from
    :func:`resolution_big_m` (``big_m``, omega + eps, unless free cycles allow less).

    A fractional cut (beyond the thesis, docs/model.md eq. FC1-FC3) narrows a side to the
    part of its phase in which the robots touched, ``[a + f_lo*(b - a), a + f_hi*(b - a)]``;
    the same two inequalities then keep those parts apart (the whole phase is
    ``f = (0, 1)``, the rule above unchanged), and the same M holds for the shorter part.
    """
    eps = graph.safety_gap
    choices = xs.choices
    for res in canonical_cuts(resolutions):
        order = add_order_variable(model, graph, xs, res)
        (a_i, b_i), (a_j, b_j) = resolution_parts(xs, res)
        off = Expr.of(2.0) - choices.selected(res.first, res.first_choice)
        off = off - choices.selected(res.second, res.second_choice)
        slack = off * resolution_big_m(graph, frame, res, big_m) if off.terms else Expr()
        tag = graph.describe(res)
        model.add_le(
            f"collision_first[{tag}]", b_i + frame.seconds(eps), a_j + frame.cycles(order) + slack
        )
        model.add_le(
            f"collision_second[{tag}]",
            b_j + frame.seconds(eps),
            a_i + frame.cycles(1 - order) + slack,
        )


def _phase_length_bound(graph: CellGraph, index: int, phase: str, omega: float) -> float:
    """Longest a phase can last, s: the prior wait's cycle, the longest path, the stay."""
    v = graph.vertices[index]
    if phase == "N":
        return omega if v.prior_wait else 0.0
    if phase == "M":
        return min(omega, v.dm_max)
    if v.is_dummy or v.max_stay is None:
        return omega
    return min(omega, v.max_stay)


def resolution_big_m(graph: CellGraph, frame: Frame, res: Resolution, generic: float) -> float:
    """M of one conditional resolution (A17).

    In free cycles x_k is an integer, and the best x_k leaves each side short by at most
    half the two phases' lengths plus eps, so ``M = (L_i + L_j)/2 + eps`` (L a phase's
    longest length) suffices; anchored cycles (x_k binary) and the time MILP use
    ``generic``, omega + eps.
    """
    if graph.anchored or frame.omega is None:
        return generic
    omega = frame.omega
    half = _phase_length_bound(graph, res.first, res.first_phase, omega)
    half += _phase_length_bound(graph, res.second, res.second_phase, omega)
    return min(generic, half / 2.0 + graph.safety_gap)


def energy_tangents(
    model: LinearModel,
    graph: CellGraph,
    xs: ScheduleVariables,
    path_cuts: Mapping[tuple[int, int], Sequence[TangentCut]],
) -> None:
    """Movement energy bounded below by tangents of its convex profile, one rule for a
    vertex's one movement and for its k alternative paths.

    One movement (the thesis's vertex, or a vertex with one path): (3.37)
    ``offset_it <= E_i + slope_it*dm_i`` in the thesis's sign convention; here each cut is
    a line ``E >= offset + slope*dm``, i.e. the thesis's slope is ``-slope``.

    k > 1 paths (Bukata et al.), disaggregated (convex hull): (A11) ``dm_i = sum_t dm_it``
    with ``dm_min_t*y_it <= dm_it <= dm_max_t*y_it``; (A12) ``E_it >= slope_tk*dm_it +
    offset_tk*y_it`` for every tangent k of path t, and ``E_i = sum_t E_it``.  The
    relaxation of each vertex's choice is its convex hull (the perspective of every
    tangent), far tighter than a big-M per tangent; with y = 1 it is (3.37).

    ``path_cuts`` holds each (vertex, path)'s tangents (path 0: a vertex's one movement).
    """
    choices = xs.choices
    for v in graph.real_vertices:
        x = xs.vertices[v.index]
        assert x.energy is not None
        if len(v.paths) <= 1:
            for t, cut in enumerate(path_cuts[(v.index, 0)]):
                model.add_le(
                    f"tangent[{v.name},{t}]", x.movement * cut.slope + cut.offset, x.energy
                )
            continue
        parts: list[Expr] = []
        energies: list[Expr] = []
        for p in v.paths:
            y = choices.path[(v.index, p.index)]
            tag = f"{v.name},{p.index}"
            dm = model.add_var(f"path_movement[{tag}]", 0.0, p.dm_max)
            e = model.add_var(f"path_energy[{tag}]", 0.0, energy=True)
            model.add_le(f"path_dm_min[{tag}]", y * p.dm_min, dm)
            model.add_le(f"path_dm_max[{tag}]", dm, y * p.dm_max)
            for k, cut in enumerate(path_cuts[(v.index, p.index)]):
                model.add_le(f"path_tangent[{tag},{k}]", dm * cut.slope + y * cut.offset, e)
            parts.append(Expr.of(dm))
            energies.append(Expr.of(e))
        model.add_eq(f"path_split[{v.name}]", x.movement, total(parts))
        model.add_eq(f"path_energy_sum[{v.name}]", x.energy, total(energies))


@dataclass
class IdleSplit:
    """How one stay is spent in idle modes (:func:`idle_split`).

    Attributes
    ----------
    share
        The stay's time the split covers: the base mode's and the other modes' times.
    cost
        Its energy, J.
    base_mode
        The mode that needs no binary (``None`` without modes).
    picks
        Per other mode, its binary and its time.
    """

    share: Expr
    cost: Expr
    base_mode: str | None
    picks: dict[str, tuple[Var, Var]]


def idle_split(
    model: LinearModel,
    tag: str,
    options: Sequence[IdleOptionLike] | None,
    selected: Expr,
    shortest_stay: float,
    longest_stay: float,
    power: float,
) -> IdleSplit:
    """Power-saving modes while waiting (beyond the thesis; Bukata 2019), one formulation
    for a vertex's W phase and for each of its alternative positions (A13).

    The base mode needs no binary: the cheapest of motors-on and the modes every stay is
    long enough for (``min_idle <= shortest_stay``, the minimal post-wait); it gets the time
    the other modes leave, ``u_0 <= L*(x - sum_m z_m)`` with ``x`` the stay's selection (the
    constant 1 for a vertex's only position) and ``L`` the longest stay.  A mode cheaper
    than the base that a stay can reach (``min_idle <= L``) gets a binary z_m and its time
    u_m: ``min_idle_m*z_m <= u_m <= L*z_m``; dearer or unreachable modes never pay (dominated
    or impossible) and get nothing.  The cost is ``P_base*u_0 + sum_m P_m*u_m``.  Measured
    against a binary on every mode, motors-on included: the same optimum and LP bound, 20 %
    fewer binaries (docs/model.md, Power-saving modes).  Without modes the stay is ``u_0``
    at ``power``.
    """
    share = Expr()
    cost = Expr()
    motors_on = selected
    picks: dict[str, tuple[Var, Var]] = {}
    base_mode: str | None = None
    if options:
        always = [o for o in options if o.min_idle <= shortest_stay + 1e-12]
        base = min(always, key=lambda o: o.power)
        base_mode = base.mode
        useful = [
            o
            for o in options
            if o not in always and o.power < base.power and o.min_idle <= longest_stay
        ]
        for opt in useful:
            z = model.add_var(f"idle_pick[{tag},{opt.mode}]", 0.0, 1.0, integer=True)
            u = model.add_var(f"idle_time[{tag},{opt.mode}]", 0.0, longest_stay)
            model.add_le(f"idle_max[{tag},{opt.mode}]", u, Expr.of(z) * longest_stay)
            if opt.min_idle > 0:
                model.add_le(f"idle_min[{tag},{opt.mode}]", Expr.of(z) * opt.min_idle, u)
            motors_on = motors_on - z
            share = share + u
            cost = cost + u * opt.power
            picks[opt.mode] = (z, u)
        model.add_le(f"idle_one[{tag}]", Expr.of(0.0), motors_on)
        power = base.power
    base_time = model.add_var(f"stay[{tag}]", 0.0, longest_stay)
    model.add_le(f"stay_max[{tag}]", base_time, motors_on * longest_stay)
    return IdleSplit(share + base_time, cost + base_time * power, base_mode, picks)


def waiting_energy(
    model: LinearModel,
    graph: CellGraph,
    xs: ScheduleVariables,
    frame: Frame,
    position_powers: Mapping[tuple[int, int], float],
    prior_powers: Mapping[tuple[int, int], float],
    idle: Mapping[tuple[int, int], Sequence[IdleOptionLike]],
) -> dict[int, Expr]:
    """The energy of every vertex's waits (energy MILP), one rule for a vertex's one
    position and path and for k alternatives: the waiting terms of the objective.

    One position without idle modes, the thesis's (3.27): ``P_W_i*(dw_i + dc_i)``, and a
    prior wait ``P_N_i*dn_i``; a dummy's initial wait at its robot's last vertex's P_W.
    With idle modes or k > 1 positions, (A13) (Bukata et al.): the W phase is split by
    position, ``dw_i + dc_i = sum_q u_iq`` with each share an :func:`idle_split` at
    position q's power (its selection x_iq; the constant 1 for the only one), bounded by
    ``dw_min_i*x_iq <= u_iq <= L_i*x_iq``, ``L_i = min(omega, max_stay_i)`` (at one
    position the lower bound repeats (3.32): it is kept for a robot that chooses and left
    out for one that does not, which keeps both kinds of cell's models as they were
    measured and captured; docs/model.md, Power-saving modes).  (A14) a prior wait whose
    price depends on the path chosen (P_N at the position the path leaves):
    ``dn_i = sum_t n_it``, ``n_it <= omega*y_it``, energy ``sum_t P_it*n_it``.  (A15) a
    dummy's wait at the closing vertex c's chosen position: ``dw_d = sum_q u_dq``,
    ``u_dq <= omega*x_cq``, energy ``sum_q P_cq*u_dq``.

    ``position_powers`` holds P_W per (vertex, position), ``prior_powers`` P_N per
    (vertex, path), ``idle`` the modes per (vertex, position) that has any.  The idle picks
    go to ``xs.choices.idle``, each stay's base mode to ``xs.choices.base_mode``.  Returns
    each vertex's complete waiting energy (dummies included).
    """
    out: dict[int, Expr] = {}
    choices = xs.choices
    period = frame.period
    for robot in graph.robots:
        for i in robot.vertices:
            v = graph.vertices[i]
            out[i] = _stay_energy(model, v, xs, frame, position_powers, idle)
            x = xs.vertices[i]
            if not v.prior_wait:
                continue
            prices = {prior_powers[(i, p.index)] for p in v.paths}
            if len(prices) == 1:
                out[i] = out[i] + x.prior_wait * prices.pop()
                continue
            parts = []
            for p in v.paths:
                n = model.add_var(f"prior[{v.name},{p.index}]", 0.0, period)
                model.add_le(
                    f"prior_max[{v.name},{p.index}]", n, choices.path[(i, p.index)] * period
                )
                out[i] = out[i] + n * prior_powers[(i, p.index)]
                parts.append(Expr.of(n))
            model.add_eq(f"prior_split[{v.name}]", x.prior_wait, total(parts))
        # the dummy waits where the closing vertex's chosen position is
        closing = graph.vertices[robot.vertices[-1]]
        d = xs.vertices[robot.dummy]
        if len(closing.positions) == 1:
            out[robot.dummy] = d.post_wait * position_powers[(closing.index, 0)]
            continue
        cost = Expr()
        parts = []
        for pos in closing.positions:
            u = model.add_var(f"initial_wait[{robot.name},{pos.index}]", 0.0, period)
            sel = choices.position[(closing.index, pos.index)]
            model.add_le(f"initial_wait_max[{robot.name},{pos.index}]", u, sel * period)
            cost = cost + u * position_powers[(closing.index, pos.index)]
            parts.append(Expr.of(u))
        model.add_eq(f"initial_wait_split[{robot.name}]", d.post_wait, total(parts))
        out[robot.dummy] = cost
    return out


def _stay_energy(
    model: LinearModel,
    v: GraphVertex,
    xs: ScheduleVariables,
    frame: Frame,
    position_powers: Mapping[tuple[int, int], float],
    idle: Mapping[tuple[int, int], Sequence[IdleOptionLike]],
) -> Expr:
    """The W phase's energy of vertex ``v`` (:func:`waiting_energy`, (3.27) and (A13))."""
    i = v.index
    x = xs.vertices[i]
    stay = x.post_wait + x.complementary_wait
    several = len(v.positions) > 1
    if not several and (i, 0) not in idle:
        return stay * position_powers[(i, 0)]
    choices = xs.choices
    period = frame.period
    # L = min(omega, max_stay) and the minimal post-wait bound each position's share (implied
    # bounds, the perspective of dw_min <= dw + dc <= L)
    longest = min(period, v.max_stay) if v.max_stay is not None else period
    shortest = 0.0 if v.is_entity else v.dw_min
    cost = Expr()
    shares: list[Expr] = []
    for pos in v.positions:
        q = pos.index
        selected = choices.position[(i, q)]
        tag = f"{v.name},{q}" if several else v.name
        split = idle_split(
            model, tag, idle.get((i, q)), selected, shortest, longest, position_powers[(i, q)]
        )
        if split.base_mode is not None:
            choices.base_mode[(i, q)] = split.base_mode
        for mode, pair in split.picks.items():
            choices.idle[(i, q, mode)] = pair
        if shortest > 0 and (several or v.chooses):
            model.add_le(f"stay_min[{tag}]", selected * shortest, split.share)
        cost = cost + split.cost
        shares.append(split.share)
    model.add_eq(f"stay_split[{v.name}]", stay, total(shares))
    return cost


class IdleOptionLike(Protocol):
    """An idle mode option: name, minimal idle time (s), power (W)."""

    @property
    def mode(self) -> str: ...

    @property
    def min_idle(self) -> float: ...

    @property
    def power(self) -> float: ...
