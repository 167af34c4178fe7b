"""robocell: energy optimisation of robotic cells (time and energy MILPs, simulators).

The public Python API (docs/api.md)::

    import robocell_cli as rc

    cell = rc.load_cell("cells/figure-2-1.yaml")
    result = rc.optimise(cell, rc.OptimiseOptions(relax=15))
    print(result.status, result.cycle_time, result.energy.evaluated)
    report = rc.check(cell, result.schedule)
    result.to_dict()                     # the JSON document `robocell optimise --json` writes

Every name is imported on first use (module ``__getattr__``), so ``import robocell_cli``
loads no solver, plotting, machine-learning or batch machinery.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from robocell_cli.version import __version__

if TYPE_CHECKING:
    from robocell_cli import simulators
    from robocell_cli.api import (
        AnytimeRun,
        SimulationRun,
        check,
        make_simulator,
        measure_cell,
        optimise,
        optimise_anytime,
        simulate,
    )
    from robocell_cli.cell.load import cell_from_dict, cell_from_text, load_cell
    from robocell_cli.cell.model import (
        Cell,
        CollisionZone,
        DurationBounds,
        IdleMode,
        Link,
        Path,
        PhaseRef,
        Position,
        Robot,
        Sample,
        SpeedRange,
        Vertex,
        WaitPower,
    )
    from robocell_cli.energy.sources import EnergyModel
    from robocell_cli.errors import (
        BackendError,
        BatchError,
        EnergyDataError,
        EstimatorError,
        EstimatorModelError,
        InputError,
        NoScheduleError,
        OptionsError,
        Problem,
        RobocellError,
        SimulatorError,
    )
    from robocell_cli.importers.bukata import import_bukata
    from robocell_cli.milp.result import SolveStatus
    from robocell_cli.output import plots
    from robocell_cli.schedule import Schedule, load_schedule
    from robocell_cli.solve.anytime import AnytimeOptions
    from robocell_cli.solve.checker import CheckReport
    from robocell_cli.solve.options import OptimiseOptions
    from robocell_cli.solve.result import EnergyFigures, Iteration, Result, StopReason
    from robocell_cli.solve.simulator import SimulationResult, Simulator

_EXPORTS: dict[str, str] = {
    # cells
    "load_cell": "robocell_cli.cell.load",
    "cell_from_text": "robocell_cli.cell.load",
    "cell_from_dict": "robocell_cli.cell.load",
    "Cell": "robocell_cli.cell.model",
    "CollisionZone": "robocell_cli.cell.model",
    "DurationBounds": "robocell_cli.cell.model",
    "IdleMode": "robocell_cli.cell.model",
    "Link": "robocell_cli.cell.model",
    "Path": "robocell_cli.cell.model",
    "PhaseRef": "robocell_cli.cell.model",
    "Position": "robocell_cli.cell.model",
    "Robot": "robocell_cli.cell.model",
    "Sample": "robocell_cli.cell.model",
    "SpeedRange": "robocell_cli.cell.model",
    "Vertex": "robocell_cli.cell.model",
    "WaitPower": "robocell_cli.cell.model",
    "import_bukata": "robocell_cli.importers.bukata",
    # optimising, checking, simulating
    "optimise": "robocell_cli.api",
    "optimise_anytime": "robocell_cli.api",
    "AnytimeRun": "robocell_cli.api",
    "AnytimeOptions": "robocell_cli.solve.anytime",
    "check": "robocell_cli.api",
    "simulate": "robocell_cli.api",
    "make_simulator": "robocell_cli.api",
    "measure_cell": "robocell_cli.api",
    "SimulationRun": "robocell_cli.api",
    "OptimiseOptions": "robocell_cli.solve.options",
    "Result": "robocell_cli.solve.result",
    "StopReason": "robocell_cli.solve.result",
    "Iteration": "robocell_cli.solve.result",
    "EnergyFigures": "robocell_cli.solve.result",
    "EnergyModel": "robocell_cli.energy.sources",
    "SolveStatus": "robocell_cli.milp.result",
    "CheckReport": "robocell_cli.solve.checker",
    "Schedule": "robocell_cli.schedule",
    "load_schedule": "robocell_cli.schedule",
    "Simulator": "robocell_cli.solve.simulator",
    "SimulationResult": "robocell_cli.solve.simulator",
    # errors
    "RobocellError": "robocell_cli.errors",
    "InputError": "robocell_cli.errors",
    "Problem": "robocell_cli.errors",
    "OptionsError": "robocell_cli.errors",
    "EnergyDataError": "robocell_cli.errors",
    "NoScheduleError": "robocell_cli.errors",
    "SimulatorError": "robocell_cli.errors",
    "BackendError": "robocell_cli.errors",
    "EstimatorError": "robocell_cli.errors",
    "EstimatorModelError": "robocell_cli.errors",
    "BatchError": "robocell_cli.errors",
}

__all__ = [
    "AnytimeOptions",
    "AnytimeRun",
    "BackendError",
    "BatchError",
    "Cell",
    "CheckReport",
    "CollisionZone",
    "DurationBounds",
    "EnergyDataError",
    "EnergyFigures",
    "EnergyModel",
    "EstimatorError",
    "EstimatorModelError",
    "IdleMode",
    "InputError",
    "Iteration",
    "Link",
    "NoScheduleError",
    "OptimiseOptions",
    "OptionsError",
    "Path",
    "PhaseRef",
    "Position",
    "Problem",
    "Result",
    "RobocellError",
    "Robot",
    "Sample",
    "Schedule",
    "SimulationResult",
    "SimulationRun",
    "Simulator",
    "SimulatorError",
    "SolveStatus",
    "SpeedRange",
    "StopReason",
    "Vertex",
    "WaitPower",
    "__version__",
    "cell_from_dict",
    "cell_from_text",
    "check",
    "import_bukata",
    "load_cell",
    "load_schedule",
    "make_simulator",
    "measure_cell",
    "optimise",
    "optimise_anytime",
    "plots",
    "simulate",
    "simulators",
]


def __getattr__(name: str) -> Any:
    if name == "simulators":
        # the registry module: create, available, register, default_for
        return importlib.import_module("robocell_cli.simulators")
    if name == "plots":
        # the figures (matplotlib): gantt(result, ax=None), power(result, ax=None), ...
        return importlib.import_module("robocell_cli.output.plots")
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'robocell_cli' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
