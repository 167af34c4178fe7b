"""``energy.sources``: the energy data of a cell, and what is missing from it."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from robocell_cli.cell.graph import build_graph
from robocell_cli.cell.load import load_cell
from robocell_cli.cell.model import Cell
from robocell_cli.energy.sources import measured_energy
from robocell_cli.errors import EnergyDataError
from tests.conftest import example

FIXTURES = Path(__file__).parent.parent / "fixtures" / "alternatives"


def _without_profiles(*paths: tuple[str, str]) -> Cell:
    """welding-two-reaches with the energy profiles of ``(vertex, path)`` removed."""
    data = yaml.safe_load(example("welding-two-reaches").read_text())
    for robot in data["robots"]:
        for vertex in robot["vertices"]:
            for path in vertex.get("paths") or []:
                if (vertex["name"], path["name"]) in paths:
                    del path["energy_profile"]
    return Cell.model_validate(data)


def test_missing_energy_of_paths_lists_every_one_by_vertex_and_path() -> None:
    """Issue 23, item 5: only the first vertex with alternatives was listed, by its name
    alone; now one error lists each path without data, in the cell's order."""
    cell = _without_profiles(("W-weld", "home-side"), ("W-home", "over-home"))
    with pytest.raises(EnergyDataError) as raised:
        measured_energy(build_graph(cell))
    assert raised.value.problems == [
        "vertex 'W-weld' path 'home-side': no energy_profile and no samples with energy",
        "vertex 'W-home' path 'over-home': no energy_profile and no samples with energy",
    ]


def test_complete_energy_data_gives_one_profile_per_path() -> None:
    graph = build_graph(_without_profiles())
    energy = measured_energy(graph)
    weld = graph.vertices[graph.index("W-weld")]
    assert [p.label for p in energy[weld.index].paths] == ["home-over", "home-side"]
    # f = 9800/t + 220 + 360 t, the second path's profile as written in the cell (by hand)
    profile = energy[weld.index].movement_profile(1)
    assert profile(2.0) == pytest.approx(9800 / 2 + 220 + 360 * 2, rel=1e-12)


def _position_trade(prior_wait: bool = False) -> Cell:
    data = yaml.safe_load(FIXTURES.joinpath("position-trade.yaml").read_text())
    data["robots"][0]["vertices"][0]["prior_wait"] = prior_wait
    return Cell.model_validate(data)


def test_waiting_prices_are_energy_data_by_position_and_by_path() -> None:
    """P_W per position as declared; P_N of a prior wait per path, at the position the path
    leaves (A at 200 W after B near, 50 W after B far: the cell's numbers)."""
    graph = build_graph(_position_trade(prior_wait=True))
    energy = measured_energy(graph)
    a = energy[graph.index("A")]
    b = energy[graph.index("B")]
    assert a.position_powers == (100.0,) and a.power_after == 100.0
    assert [p.power_before for p in a.paths] == [200.0, 50.0]
    assert b.position_powers == (200.0, 50.0)
    with pytest.raises(ValueError, match="'B' has 2 positions"):
        _ = b.power_after
    with pytest.raises(ValueError, match="'A': its prior wait's power depends on the path"):
        _ = a.power_before


def test_a_vertex_of_the_thesis_has_its_two_powers() -> None:
    """One path and one position: P_N and P_W as the cell's ``wait_power`` gives them."""
    graph = build_graph(load_cell(example("figure-2-1")))
    energy = measured_energy(graph)
    for gv in graph.real_vertices:
        ve = energy[gv.index]
        vertex = graph.cell.find_vertex(gv.name)
        assert vertex.wait_power is not None
        assert ve.position_powers == (vertex.wait_power.after,)
        assert ve.power_before == vertex.wait_power.before
