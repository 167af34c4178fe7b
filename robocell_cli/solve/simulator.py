"""The simulator interface: what the loop asks of Process Simulate or any stand-in.

A simulator can

- measure a vertex at a joint-speed limit: its movement duration (s), and its energy (J)
  where its controller can measure energy (``measures_energy``; a "default controller"
  cannot), and the waiting power before and after the movement (W) where measurable;
- run a whole schedule and report what happened: per vertex duration and energy, the
  cell's energy and cycle time, and every collision as (vertex, phase, vertex, phase,
  time interval).

This module holds only the protocol and the data it exchanges, so that the solve layer
depends on no simulator; the registry and the implementations live in
:mod:`robocell_cli.simulators`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

from robocell_cli.cell.model import Cell, Phase
from robocell_cli.errors import SimulatorError as SimulatorError
from robocell_cli.schedule import Schedule


@dataclass(frozen=True)
class Measurement:
    """A vertex simulated at one joint-speed limit.

    Attributes
    ----------
    vertex
        Vertex name.
    speed
        Joint-speed limit, %.
    duration
        Movement duration, s.
    energy
        Movement energy, J; ``None`` when the controller cannot measure energy.
    power_before, power_after
        Waiting power at the start and end pose, W; ``None`` when not measurable.
    features
        Kinematic features (name -> value, SI units) for the energy estimator, if any.
    """

    vertex: str
    speed: float
    duration: float
    energy: float | None
    power_before: float | None = None
    power_after: float | None = None
    features: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class Collision:
    """Two phases of vertices of different robots in contact during [start, end] (s)."""

    first: str
    first_phase: Phase
    second: str
    second_phase: Phase
    start: float
    end: float

    def pair_label(self) -> str:
        """``B2:M x C2:W``, the two phases in contact."""
        return f"{self.first}:{self.first_phase} x {self.second}:{self.second_phase}"

    def key(self) -> tuple[str, str, str, str]:
        """Order-independent identity of the pair of phases."""
        a, b = (self.first, self.first_phase), (self.second, self.second_phase)
        lo, hi = sorted((a, b))
        return (lo[0], lo[1], hi[0], hi[1])


@dataclass(frozen=True)
class PathFault:
    """A robot touching a fixed obstacle, or itself, during [start, end] (s) of a phase.

    A fault of the path (its poses), not of the schedule: no timing avoids it, so it is
    never turned into a collision cut; the path (its positions, via-points) must change.

    Attributes
    ----------
    robot
        The robot.
    vertex, phase
        The phase during which it happens.
    obstacle
        The obstacle's name, or ``None`` for a self collision (two links of the robot).
    start, end
        Sample interval of the contact, s.
    """

    robot: str
    vertex: str
    phase: Phase
    obstacle: str | None
    start: float
    end: float

    def label(self) -> str:
        """``A2:M x fence`` or ``A2:M x itself``."""
        other = repr(self.obstacle) if self.obstacle is not None else "itself"
        return f"{self.vertex}:{self.phase} x {other}"


@dataclass(frozen=True)
class SimulatedVertex:
    """What one vertex did when a schedule was run (s, J)."""

    name: str
    start: float
    duration: float
    energy: float | None
    wait_energy: float | None


@dataclass(frozen=True)
class SimulationResult:
    """What running a schedule in a simulator did.

    Attributes
    ----------
    vertices
        Per vertex, cell order.
    energy
        Energy of the whole cell over one cycle, J (movements and waits); ``None`` when the
        simulator cannot measure energy.
    cycle_time
        Time from the cycle's start to the end of its last phase, s.
    collisions
        Every collision found, merged over time.
    faults
        Every contact of a robot with an obstacle or with itself (:class:`PathFault`).
    """

    vertices: tuple[SimulatedVertex, ...]
    energy: float | None
    cycle_time: float
    collisions: tuple[Collision, ...]
    faults: tuple[PathFault, ...] = ()


@runtime_checkable
class PathMeasuring(Protocol):
    """A simulator that can also measure one alternative path into a vertex (the physics
    simulator); the loop measures unmeasured paths through it."""

    def measure_path(self, cell: Cell, vertex: str, path: str, speed: float) -> Measurement:
        """Simulate the path labelled ``path`` into ``vertex`` alone at ``speed`` (%)."""
        ...


RunOutcome = SimulationResult
"""The former name of :class:`SimulationResult`, kept for simulators written against it."""


@runtime_checkable
class Simulator(Protocol):
    """What robocell needs of a simulator."""

    name: str

    def measures_energy(self, cell: Cell) -> bool:
        """Whether :meth:`measure` returns energies for this cell."""
        ...

    def measure(self, cell: Cell, vertex: str, speed: float) -> Measurement:
        """Simulate vertex ``vertex`` alone at joint-speed limit ``speed`` (%)."""
        ...

    def run(self, cell: Cell, schedule: Schedule) -> SimulationResult:
        """Run a whole schedule (starts, waits, speed limits) and report what happened."""
        ...
