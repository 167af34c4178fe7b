"""Cell-format rules for positions, paths and free orders, with located errors."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml
from typer.testing import CliRunner

from robocell_cli.cell.model import Cell, CellCrossReferenceError
from robocell_cli.cli.app import app


def _cell(vertices: list[dict[str, Any]], **kw: Any) -> dict[str, Any]:
    data: dict[str, Any] = {"name": "alt", "robots": [{"name": "R", "vertices": vertices}]}
    data.update(kw)
    return data


def _move(**kw: Any) -> dict[str, Any]:
    return {"movement": {"min": 1.0, "max": 2.0}, "energy_profile": {0: 1.0}, **kw}


def _problems(data: dict[str, Any]) -> list[tuple[tuple[str | int, ...], str]]:
    with pytest.raises(CellCrossReferenceError) as info:
        Cell.model_validate(data)
    return info.value.problems


def _two_positions() -> list[dict[str, Any]]:
    return [{"name": "p", "wait_power": 1.0}, {"name": "q", "wait_power": 2.0}]


def test_valid_free_order_of_three() -> None:
    names = ["a", "b", "c"]
    vertices = [
        {"name": n, "paths": [_move(**{"from": m}) for m in names if m != n]} for n in names
    ]
    cell = Cell.model_validate(_cell(vertices))
    assert cell.robots[0].has_alternatives


def test_position_no_path_reaches() -> None:
    vertices = [
        {"name": "a", **_move()},
        {
            "name": "b",
            "positions": _two_positions(),
            "paths": [_move(**{"from": "a", "to_position": "p"})],
        },
    ]
    # a's implicit path from b joins b's several positions: it needs paths
    vertices[0] = {"name": "a", "paths": [_move(**{"from": "b", "from_position": "p"})]}
    problems = _problems(_cell(vertices))
    assert (
        ("robots", 0, "vertices", 1, "positions", 1),
        "no path reaches or leaves position 'q' of 'b'",
    ) in problems


def test_path_between_unknown_positions() -> None:
    vertices = [
        {"name": "a", "paths": [_move(**{"from": "b", "from_position": "x"})]},
        {"name": "b", "positions": _two_positions(), "paths": [_move(**{"from": "a"})]},
    ]
    problems = _problems(_cell(vertices))
    locs = [loc for loc, _ in problems]
    assert ("robots", 0, "vertices", 0, "paths", 0, "from_position") in locs
    assert ("robots", 0, "vertices", 1, "paths", 0, "to_position") in locs
    assert any("has no position 'x'" in msg for _, msg in problems)
    assert any("several positions; say which one" in msg for _, msg in problems)


def test_order_graph_without_a_full_cycle() -> None:
    # c can only follow a, b only follow a: no cycle visits all three
    vertices = [
        {"name": "a", "paths": [_move(**{"from": "c"}), _move(**{"from": "b"})]},
        {"name": "b", "paths": [_move(**{"from": "a"})]},
        {"name": "c", "paths": [_move(**{"from": "a"})]},
    ]
    problems = _problems(_cell(vertices))
    assert problems[0][0] == ("robots", 0, "vertices")
    assert "no cycle that visits every vertex once" in problems[0][1]


def test_zone_naming_an_unknown_alternative() -> None:
    vertices = [{"name": "a", **_move(wait_power={"before": 1, "after": 1})}]
    data = _cell(vertices)
    data["robots"].append(
        {
            "name": "S",
            "vertices": [
                {"name": "s1", "positions": [{"name": "p", "wait_power": 1.0}], **_move()}
            ],
        }
    )
    data["collision_zones"] = [
        {
            "between": [
                {"vertex": "a", "phase": "M", "path": "nope"},
                {"vertex": "s1", "phase": "W", "position": "zz"},
            ]
        }
    ]
    problems = _problems(data)
    locs = [loc for loc, _ in problems]
    assert ("collision_zones", 0, "between", 0, "path") in locs
    assert ("collision_zones", 0, "between", 1, "position") in locs


def test_paths_and_movement_exclusive() -> None:
    vertices = [{"name": "a", **_move(), "paths": [_move(**{"from": "a"})]}]
    problems = _problems(_cell(vertices))
    assert (
        ("robots", 0, "vertices", 0, "movement"),
        "a vertex with paths gives movement per path (paths[].movement)",
    ) in problems


# -- free orders beyond the exact check (issue 25) ------------------------------------------

OPERATIONS = [f"o{k:02d}" for k in range(24)]
"""A free order of 24 operations: more than the exact tour check covers (MAX_TOUR_CHECK)."""


def _free_order(allowed: dict[str, list[str]]) -> dict[str, Any]:
    """A cell whose one robot does ``OPERATIONS``, each after any of ``allowed[name]``."""
    return _cell(
        [{"name": n, "paths": [_move(**{"from": m}) for m in allowed[n]]} for n in OPERATIONS]
    )


def _any_order_except(followed_only_by: dict[str, str]) -> dict[str, list[str]]:
    """Every operation may follow every other, except that each key may be followed only by
    its value."""
    return {
        n: [
            m
            for m in OPERATIONS
            if m != n and (m not in followed_only_by or followed_only_by[m] == n)
        ]
        for n in OPERATIONS
    }


def test_the_tour_check_covers_fewer_operations_than_these_orders() -> None:
    from robocell_cli.cell.order_graph import MAX_TOUR_CHECK

    assert len(OPERATIONS) > MAX_TOUR_CHECK


def test_24_operations_two_of_which_only_one_may_follow_are_refused_at_load(
    tmp_path: Path,
) -> None:
    """o03 and o07 may each be followed only by o10: in a cycle through every operation
    each has a successor of its own, so no such cycle exists, although every operation has
    a predecessor and a successor and every one can reach every other."""
    cell = tmp_path / "free-order.yaml"
    cell.write_text(yaml.safe_dump(_free_order(_any_order_except({"o03": "o10", "o07": "o10"}))))
    result = CliRunner().invoke(app, ["validate", str(cell)])
    assert result.exit_code == 2, result.output
    assert (
        "robots[0].vertices: the order graph of robot 'R' (its paths' `from`) has no cycle "
        "that visits every vertex once and closes at its last vertex 'o23': 'o03', 'o07' may "
        "only be followed by 'o10': 2 vertices, 1 successor(s)"
    ) in result.stderr


def test_24_operations_whose_second_half_cannot_return_are_refused() -> None:
    """o00-o11 may be done in any order and so may o12-o23, and o12 may follow o11, but no
    operation of the second half may be followed by one of the first."""
    first, second = OPERATIONS[:12], OPERATIONS[12:]
    allowed = {n: [m for m in first if m != n] for n in first}
    allowed.update({n: [m for m in second if m != n] for n in second})
    allowed["o12"].append("o11")
    problems = _problems(_free_order(allowed))
    assert problems == [
        (
            ("robots", 0, "vertices"),
            "the order graph of robot 'R' (its paths' `from`) has no cycle that visits every "
            "vertex once and closes at its last vertex 'o23': no path leads from 'o12', "
            "'o13', 'o14', 'o15', 'o16', 'o17', 'o18', 'o19' and 4 more back to 'o00', "
            "'o01', 'o02', 'o03', 'o04', 'o05', 'o06', 'o07' and 4 more",
        )
    ]


def test_24_operations_one_of_which_nothing_may_follow_are_refused() -> None:
    allowed = {n: [m for m in OPERATIONS if m not in (n, "o05")] for n in OPERATIONS}
    (problem,) = _problems(_free_order(allowed))
    assert problem[0] == ("robots", 0, "vertices")
    assert problem[1].endswith(": no vertex may follow 'o05' (no path starts there)")


@pytest.mark.parametrize(
    "allowed",
    [
        # only the listed order's ring: the one cycle
        {n: [OPERATIONS[k - 1]] for k, n in enumerate(OPERATIONS)},
        # the ring's two predecessors each: o00..o23 in order, and more
        {n: [OPERATIONS[k - 1], OPERATIONS[k - 2]] for k, n in enumerate(OPERATIONS)},
        # any order at all
        {n: [m for m in OPERATIONS if m != n] for n in OPERATIONS},
    ],
    ids=["ring", "two-predecessors", "any-order"],
)
def test_24_operations_with_a_cycle_through_all_validate(allowed: dict[str, list[str]]) -> None:
    cell = Cell.model_validate(_free_order(allowed))
    assert [v.name for v in cell.robots[0].vertices] == OPERATIONS


def test_the_fast_conditions_never_refuse_an_order_that_has_a_cycle() -> None:
    """On 3,000 random order graphs of 2-8 operations the necessary conditions refuse only
    graphs the exact search (dynamic programming over subsets) finds no cycle in."""
    import random

    from robocell_cli.cell.order_graph import has_closing_tour, order_graph_obstacle

    rng = random.Random(25)
    refused = without_cycle = 0
    for _ in range(3000):
        n = rng.randint(2, 8)
        density = rng.choice([0.15, 0.3, 0.5])
        successors = {
            k: {j for j in range(n) if j != k and rng.random() < density} for k in range(n)
        }
        reason = order_graph_obstacle(successors, [f"v{k}" for k in range(n)])
        has_cycle = has_closing_tour(successors, n)
        assert reason is None or not has_cycle, (successors, reason)
        refused += reason is not None
        without_cycle += not has_cycle
    # and they are worth having: most graphs without a cycle are caught by them alone
    assert refused > 0.9 * without_cycle
