"""``energy.sources``: the energy data of a cell, and what is missing from it."""

from __future__ import annotations

import pytest
import yaml

from robocell_cli.cell.graph import build_graph
from robocell_cli.cell.model import Cell
from robocell_cli.energy.sources import measured_energy
from robocell_cli.errors import EnergyDataError
from tests.conftest import example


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
