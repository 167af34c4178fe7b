"""From a simulated collision to a cut: fractional collision cuts (docs/model.md FC1-FC3).

A collision outside the declared zones cuts only the parts of the two movements in which
the robots touched (:func:`collision_cut`, :func:`contact_window`); :func:`learn_cut` says
how a new cut joins the cuts the MILP already has (added, merged, or the whole-phase
fallback).  Used by the simulate-optimise-resolve loop (:mod:`robocell_cli.solve.loop`).
"""

from __future__ import annotations

import math
from collections.abc import Collection
from dataclasses import replace

from robocell_cli.cell.graph import WHOLE_PHASE, CellGraph, Resolution, Window
from robocell_cli.schedule import Schedule
from robocell_cli.solve.simulator import Collision, SimulationResult

CONTACT_MARGIN = 0.02
"""Fraction of a movement's duration by which a fractional cut's window is widened on each
side of the contact found (then clamped to [0, 1]): the contact interval a simulator
reports is sampled (the physics simulator's every 0.02 s, widened by half a step), and
the interpolation phase runs a movement up to one 0.01 % speed step faster than scheduled
(at most 0.1 % of its duration, at a 10 % limit), so without a margin the next schedule
could touch just outside the window and need another cut."""

WINDOW_STEP_INVERSE = 1e4
"""A fractional cut's window is rounded outwards to steps of 1 / this (1e-4 of a phase)."""

MAX_CUTS_PER_PAIR = 4
"""Fractional cuts of one phase pair before the loop falls back to the whole-phase cut."""


def contact_window(
    start: float, duration: float, contact: tuple[float, float], omega: float
) -> Window:
    """The part of a movement in which a contact happened, as fractions of its duration.

    ``f = (t - start) / duration`` for the contact's times ``t`` (taken modulo the cycle
    time ``omega`` around the movement), widened by :data:`CONTACT_MARGIN` on both sides,
    rounded outwards to 1e-4 and clamped to [0, 1].  The physics simulator's override is an
    exact time scaling of one path (docs/physics.md), so the pose at a fraction of the
    movement is the same at every speed limit: the window names where on the path the
    robot touched, whatever duration the next schedule gives the movement.  A movement of
    no duration is its whole window.
    """
    if not duration > 0.0:
        return WHOLE_PHASE
    half = 0.5 * (contact[1] - contact[0])
    centre = (0.5 * (contact[0] + contact[1]) - start) % omega
    if centre > 0.5 * (duration + omega):
        centre -= omega  # just before the movement's start (a widened sample)
    lo = (centre - half) / duration - CONTACT_MARGIN
    hi = (centre + half) / duration + CONTACT_MARGIN
    if lo > 1.0 or hi < 0.0:
        return WHOLE_PHASE  # not within the movement: no part to name
    # outwards to 1e-4 (a readable cut), ignoring float noise far below that step
    lo = math.floor(lo * WINDOW_STEP_INVERSE + 1e-6) / WINDOW_STEP_INVERSE
    hi = math.ceil(hi * WINDOW_STEP_INVERSE - 1e-6) / WINDOW_STEP_INVERSE
    return max(0.0, lo), min(1.0, hi)


def collision_cut(
    graph: CellGraph, schedule: Schedule, simulation: SimulationResult, collision: Collision
) -> Resolution:
    """The cut a simulated collision asks for (normalised).

    A declared collision zone on these phases stays the whole-phase resolution (the zone
    says the whole phases conflict).  Otherwise each movement side (M) is narrowed to the
    part in which the robots touched (:func:`contact_window`, with the movement's simulated
    start and duration); a waiting side (N, W) is static and keeps its whole phase.
    ``KeyError`` for a vertex the schedule does not have.
    """
    res = schedule.chosen_resolution(
        graph, collision.first, collision.first_phase, collision.second, collision.second_phase
    )
    if res.normalised() in {z.normalised() for z in graph.collision_zones}:
        return res.normalised()
    ran = {v.name: v for v in simulation.vertices}
    contact = (collision.start, collision.end)
    windows = []
    for index, phase in ((res.first, res.first_phase), (res.second, res.second_phase)):
        name = graph.vertices[index].name
        if phase != "M" or graph.vertices[index].is_dummy:
            windows.append(WHOLE_PHASE)
            continue
        scheduled = schedule.vertex(name)
        run = ran.get(name)
        start = run.start if run is not None else scheduled.start
        duration = run.duration if run is not None else scheduled.movement
        windows.append(contact_window(start, duration, contact, schedule.cycle_time))
    return replace(res, first_window=windows[0], second_window=windows[1]).normalised()


def _windows_meet(a: Window, b: Window) -> bool:
    return a[0] <= b[1] and b[0] <= a[1]


def _hull(a: Window, b: Window) -> Window:
    return (min(a[0], b[0]), max(a[1], b[1]))


def learn_cut(
    cut: Resolution, current: list[Resolution], fresh: Collection[Resolution] = ()
) -> list[tuple[Resolution, set[Resolution]]]:
    """How a new collision's cut joins the cuts ``current`` in the MILP: ``[(cut to add,
    cuts it replaces)]``, empty when nothing new is learned.  ``fresh``: the cuts of
    ``current`` learned from the same simulation (a contact inside one of them is part of
    what it already covers, not a contact the MILP failed to prevent).

    - a pair whose whole-phase cut is in the MILP learns nothing (the thesis's loop: the
      collision is unresolvable);
    - a whole-phase cut (a declared zone, or windows that span both phases) is added and
      replaces the pair's fractional cuts;
    - a fractional cut whose windows meet those of a cut of the same pair on both sides
      merges with it into one cut over the hull of their windows; if the hull is that cut
      itself, nothing is learned where the cut is fresh, and otherwise (the robots touched
      inside parts the cut already keeps apart) the pair falls back to its whole-phase cut;
    - otherwise it is another cut of the pair (several cuts per pair), up to
      :data:`MAX_CUTS_PER_PAIR`, beyond which the pair falls back to its whole-phase cut.

    Every step adds a cut or strictly widens one, and a pair ends at worst with the
    thesis's whole-phase cut, so the loop terminates (at the latest at its iteration limit).
    """
    pair = cut.pair()
    same = {r: r.normalised() for r in current if r.normalised().pair() == pair}
    if pair in same.values():
        return []
    if cut.whole:
        return [(cut, set(same))]
    for old, known in same.items():
        if _windows_meet(known.first_window, cut.first_window) and _windows_meet(
            known.second_window, cut.second_window
        ):
            merged = replace(
                cut,
                first_window=_hull(known.first_window, cut.first_window),
                second_window=_hull(known.second_window, cut.second_window),
            )
            if merged == known:
                return [] if old in fresh else [(pair, set(same))]
            return [(merged, {old})]
    if len(same) >= MAX_CUTS_PER_PAIR:
        return [(pair, set(same))]
    return [(cut, set())]
