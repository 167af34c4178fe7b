"""The incumbent and bound an anytime run's threads share."""

from __future__ import annotations

import math
import threading
import time

from robocell_cli.schedule import Schedule
from robocell_cli.solve.anytime.options import ProgressCallback
from robocell_cli.solve.result import (
    Progress,
)
from robocell_cli.solve.result import relative_gap as _gap


class _State:
    """Incumbent and bound, shared by the search and the bound thread."""

    def __init__(self, started: float, say: ProgressCallback | None) -> None:
        self.lock = threading.Lock()
        self.started = started
        self.energy: float | None = None
        self.values: list[float] | None = None
        self.schedule: Schedule | None = None
        self.source = ""
        self.bound: float | None = None
        self.full_energy: float | None = None
        """The full MILP's incumbent objective (reported, never used by the search)."""
        self.history: list[Progress] = []
        self.first_feasible: float | None = None
        self._say = say

    def _record(self, source: str) -> None:
        energy = self.energy
        if self.full_energy is not None and (energy is None or self.full_energy < energy):
            energy = self.full_energy
        p = Progress(time.perf_counter() - self.started, energy, self.bound, source)
        self.history.append(p)
        if self._say is not None:
            self._say(p)

    def offer(self, energy: float, values: list[float], schedule: Schedule, source: str) -> bool:
        with self.lock:
            if self.energy is not None and energy >= self.energy:
                return False
            self.energy, self.values, self.schedule, self.source = energy, values, schedule, source
            if self.first_feasible is None:
                self.first_feasible = time.perf_counter() - self.started
            self._record(source)
            return True

    def raise_bound(self, bound: float, source: str) -> None:
        with self.lock:
            # a solve cut short before its first LP reports -inf: no bound yet
            if not math.isfinite(bound) or (self.bound is not None and bound <= self.bound):
                return
            if self.energy is not None:
                bound = min(bound, self.energy)
            self.bound = bound
            self._record(source)

    def full_incumbent(self, energy: float) -> None:
        with self.lock:
            if math.isnan(energy) or (self.full_energy is not None and energy >= self.full_energy):
                return
            self.full_energy = energy
            if self.first_feasible is None:
                self.first_feasible = time.perf_counter() - self.started
            self._record("full MILP")

    def proven(self, relative_gap: float) -> bool:
        """Whether the checked incumbent is within ``relative_gap`` of the bound.

        The full MILP's incumbent (``full_energy``) does not count: it has not passed the
        checker, and the run would otherwise stop on a schedule it may refuse.
        """
        with self.lock:
            gap = _gap(self.energy, self.bound)
            return gap is not None and gap <= relative_gap
