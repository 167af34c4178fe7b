"""The cross-reference rules of cell/validate.py, called directly: each returns exactly the
located problem a hand-edited Figure 2.1 cell has, and nothing on the valid cell."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pytest
import yaml

from robocell_cli.cell.load import load_cell
from robocell_cli.cell.model import (
    Cell,
    CellCrossReferenceError,
    CollisionZone,
    Link,
    Robot,
)
from robocell_cli.cell.validate import (
    Problem,
    alternative_problems,
    compatible_position_problems,
    cross_reference_problems,
    first_vertex_uses,
    link_problems,
    robot_name_problems,
    vertex_name_problems,
    vertex_problems,
    zero_height_cycle_problems,
    zone_problems,
)
from tests.conftest import example

Edit = Callable[[dict[str, Any]], None]


def _figure_2_1_data(edit: Edit) -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load(example("figure-2-1").read_text())
    edit(data)
    return data


def _unchecked(edit: Edit) -> Cell:
    """Figure 2.1 edited by ``edit``: its parts validated, the cross-references not."""
    data = _figure_2_1_data(edit)
    return Cell.model_construct(
        name=data["name"],
        robots=[Robot.model_validate(robot) for robot in data["robots"]],
        links=[Link.model_validate(link) for link in data.get("links", [])],
        collision_zones=[CollisionZone.model_validate(z) for z in data.get("collision_zones", [])],
    )


def _robot_of(cell: Cell) -> dict[str, int]:
    return {name: r for name, (r, _) in first_vertex_uses(cell).items()}


def _every_rule(cell: Cell) -> list[Problem]:
    uses, robot_of = first_vertex_uses(cell), _robot_of(cell)
    problems: list[Problem] = []
    for r, robot in enumerate(cell.robots):
        problems += robot_name_problems(cell, r)
        for v in range(len(robot.vertices)):
            problems += vertex_name_problems(cell, r, v, uses)
            problems += vertex_problems(cell, r, v)
    problems += link_problems(cell, robot_of)
    problems += zone_problems(cell, robot_of)
    problems += compatible_position_problems(cell, robot_of)
    return problems + zero_height_cycle_problems(cell)


def test_a_valid_cell_has_no_problem(figure_2_1: Cell) -> None:
    assert _every_rule(figure_2_1) == []
    assert cross_reference_problems(figure_2_1) == []


def test_a_valid_cell_with_alternatives_has_no_problem() -> None:
    cell = load_cell(example("assembly-free-order"))
    alternatives = [r for r, robot in enumerate(cell.robots) if robot.has_alternatives]
    assert alternatives
    assert [alternative_problems(cell, r) for r in alternatives] == [[] for _ in alternatives]
    assert cross_reference_problems(cell) == []


def _rename_c1_to_b1(data: dict[str, Any]) -> None:
    data["robots"][2]["vertices"][0]["name"] = "B1"


def test_a_duplicate_vertex_name_is_located_at_the_later_vertex() -> None:
    cell = _unchecked(_rename_c1_to_b1)
    uses = first_vertex_uses(cell)
    assert vertex_name_problems(cell, 1, 0, uses) == []
    assert vertex_name_problems(cell, 2, 0, uses) == [
        (
            ("robots", 2, "vertices", 0, "name"),
            "vertex name 'B1' already used in robot 'B'; names must be unique in the cell",
        )
    ]


def test_a_duplicate_robot_name_names_the_first_robot() -> None:
    cell = _unchecked(lambda d: d["robots"][2].update(name="A"))
    assert robot_name_problems(cell, 0) == []
    assert robot_name_problems(cell, 2) == [
        (("robots", 2, "name"), "robot name 'A' already used by robots[0]")
    ]


def _link_to_z9(data: dict[str, Any]) -> None:
    data["links"][0]["to"] = "Z9"


def test_a_link_to_an_unknown_vertex_is_located_at_its_end() -> None:
    cell = _unchecked(_link_to_z9)
    assert link_problems(cell, _robot_of(cell)) == [(("links", 0, "to"), "unknown vertex 'Z9'")]


def test_a_zone_within_one_robot_is_located_at_the_zone() -> None:
    cell = _unchecked(lambda d: d["collision_zones"][0].update(between=["B1:M", "B2:M"]))
    assert zone_problems(cell, _robot_of(cell)) == [
        (
            ("collision_zones", 0),
            "a collision zone pairs vertices of two different robots; both belong to 'B'",
        )
    ]


def test_a_max_stay_below_the_post_wait_is_a_vertex_problem() -> None:
    cell = _unchecked(lambda d: d["robots"][1]["vertices"][1].update(max_stay=0.5))
    assert vertex_problems(cell, 1, 0) == []
    assert vertex_problems(cell, 1, 1) == [
        (("robots", 1, "vertices", 1, "max_stay"), "max_stay (0.5 s) is below post_wait (1.0 s)")
    ]


def test_a_link_back_within_one_cycle_is_a_zero_height_cycle() -> None:
    # A1 -> B2 (2 s) and B2 -> A1 in the same cycle: each must finish before the other
    cell = _unchecked(lambda d: d["links"].append({"from": "B2", "to": "A1"}))
    assert zero_height_cycle_problems(cell) == [
        (
            ("links",),
            "these vertices form a cycle of precedences within one cycle (height 0) that no "
            "cycle time can satisfy: A1 -> B2 -> A1",
        )
    ]


@pytest.mark.parametrize("edit", [_rename_c1_to_b1, _link_to_z9], ids=["name", "link"])
def test_the_validator_raises_what_cross_reference_problems_finds(edit: Edit) -> None:
    expected = cross_reference_problems(_unchecked(edit))
    assert expected
    with pytest.raises(CellCrossReferenceError) as raised:
        Cell.model_validate(_figure_2_1_data(edit))
    assert raised.value.problems == expected
