"""``robocell_cli.optimise_anytime``: the public entry point of the anytime solve."""

from __future__ import annotations

import pytest

import robocell_cli as rc
from tests.conftest import example


def test_api_anytime_matches_the_exact_optimise() -> None:
    """figure-2-1 at the time optimum lengthened by 10 %: the anytime run proves the
    optimum that rc.optimise (the exact loop) finds (relative 1e-6, the solvers' gap)."""
    cell = rc.load_cell(example("figure-2-1"))
    exact = rc.optimise(cell, rc.OptimiseOptions(relax=10.0))
    run = rc.optimise_anytime(cell, rc.AnytimeOptions(time_limit=30.0), relax=10.0)
    assert run.anytime.stopped == "proven optimal"
    assert run.result.status == rc.SolveStatus.OPTIMAL
    # two solves' time optima (lengthened alike): equal within the solvers' tolerance
    assert run.result.cycle_time == pytest.approx(exact.cycle_time, rel=1e-6)
    assert exact.energy.milp is not None
    assert run.result.energy.milp == pytest.approx(exact.energy.milp, rel=1e-6)
    assert run.result.schedule is not None
    assert rc.check(cell, run.result.schedule, all_zones=True).ok
    assert run.simulation is not None and not run.simulation.collisions


def test_optimise_with_the_anytime_method_is_the_anytime_run() -> None:
    """Issue 23, item 2: ``rc.optimise(cell, OptimiseOptions(method="anytime"))``: one
    entry point, one result.  On figure-2-1 at 10 % over the time optimum it proves the
    loop's optimum (relative 1e-6, the solvers' gap), and its result has a stop reason,
    its graph and its simulation as the loop's has."""
    cell = rc.load_cell(example("figure-2-1"))
    exact = rc.optimise(cell, rc.OptimiseOptions(relax=10.0))
    result = rc.optimise(cell, rc.OptimiseOptions(method="anytime", relax=10.0, time_limit=30.0))
    assert result.stop_reason == rc.StopReason.PROVEN_OPTIMAL == "proven optimal"
    assert result.status == rc.SolveStatus.OPTIMAL
    assert result.cycle_time == pytest.approx(exact.cycle_time, rel=1e-6)
    assert exact.energy.milp is not None
    assert result.energy.milp == pytest.approx(exact.energy.milp, rel=1e-6)
    assert result.graph is not None and result.graph.cell.name == "figure-2-1"
    assert result.simulation is not None and not result.simulation.collisions
    assert result.energy.simulated == pytest.approx(result.simulation.energy, rel=1e-12)
    assert exact.energy.simulated is not None
    # the same schedule simulated the same way (the replay simulator): within the gap
    assert result.energy.simulated == pytest.approx(exact.energy.simulated, rel=1e-6)
    # its search travels with it: the last change is the optimum proven
    assert exact.search is None and result.search is not None
    assert result.search.first_feasible_seconds is not None and result.search.history
    last = result.search.history[-1]
    assert last.energy == pytest.approx(result.energy.milp, rel=1e-9)
    assert last.gap is not None and last.gap <= 1e-6
    doc = result.to_dict()
    assert doc["stopped"] == "proven optimal" and doc["cell"] == "figure-2-1"
    assert result.schedule is not None
    assert rc.check(cell, result.schedule, all_zones=True).ok


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"objective": "time"}, "the anytime method minimises energy: objective time"),
        ({"energy": "estimator"}, "energy estimator does not apply"),
        ({"time_limit": None}, "the anytime method needs a time_limit"),
        ({"cuts": "all"}, "cuts does not apply to the anytime method"),
        ({"max_iterations": 3}, "max_iterations does not apply to the anytime method"),
    ],
)
def test_what_the_anytime_method_would_not_use_is_refused(
    options: dict[str, object], message: str
) -> None:
    """None is silently ignored (issue 23: ``--anytime`` dropped ``--cuts`` and
    ``--max-iterations``)."""
    with pytest.raises(rc.OptionsError, match=message):
        rc.OptimiseOptions(method="anytime", **options)


def test_the_seed_is_the_anytime_method_s_and_the_method_is_checked() -> None:
    with pytest.raises(rc.OptionsError, match="seed applies to the anytime method only"):
        rc.OptimiseOptions(seed=3)
    with pytest.raises(rc.OptionsError, match="method must be loop or anytime"):
        rc.OptimiseOptions(method="fast")  # type: ignore[arg-type]
    assert rc.OptimiseOptions(method="anytime", seed=3).seed == 3
