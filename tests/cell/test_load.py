"""Validation rules: one deliberately broken cell per rule (tests/fixtures/invalid)."""

from __future__ import annotations

from pathlib import Path

import pytest

from robocell_cli.cell.load import InputError, Problem, cell_from_text, dump_cell, load_cell
from tests.conftest import EXAMPLE_CELLS, FIXTURES, INVALID_CELLS


def _expectation(path: Path) -> tuple[str, str]:
    first = path.read_text().splitlines()[0]
    assert first.startswith("# expect:"), path
    loc, _, message = first.removeprefix("# expect:").partition("|")
    return loc.strip(), message.strip()


@pytest.mark.parametrize("path", INVALID_CELLS, ids=lambda p: p.stem)
def test_invalid_cell_is_reported_at_its_place(path: Path) -> None:
    """Each fixture names the document path and a message fragment its error must carry."""
    loc, message = _expectation(path)
    with pytest.raises(InputError) as info:
        load_cell(path)
    problems = info.value.problems
    assert any(p.path == loc and message in p.message for p in problems), [str(p) for p in problems]
    for problem in problems:
        assert problem.file == str(path)
        text = str(problem)
        assert "\n" not in text  # one line per problem


def test_unknown_key_points_at_the_key_line_and_column() -> None:
    path = FIXTURES / "invalid" / "unknown-key.yaml"
    with pytest.raises(InputError) as info:
        load_cell(path)
    (problem,) = info.value.problems
    # line 8 of the file is "        post_wiat: 1.0": the key starts in column 9
    assert (problem.line, problem.column) == (8, 9)


def test_cross_rule_error_is_located() -> None:
    path = FIXTURES / "invalid" / "link-unknown-vertex.yaml"
    with pytest.raises(InputError) as info:
        load_cell(path)
    (problem,) = info.value.problems
    # "links: [{from: v, to: nowhere}]" is line 8 (after the expect comment);
    # "nowhere" starts in column 23
    assert (problem.line, problem.column) == (8, 23)


def test_several_problems_are_all_reported() -> None:
    text = (
        "name: c\nrobots:\n  - name: R\n    vertices:\n"
        "      - {name: v, movement: {min: -1, max: 2}, post_wiat: 1}\n"
    )
    with pytest.raises(InputError) as info:
        cell_from_text(text, "x.yaml")
    paths = sorted(p.path for p in info.value.problems)
    assert paths == ["robots[0].vertices[0].movement.min", "robots[0].vertices[0].post_wiat"]


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        (b"", "empty file"),
        (b"\x00\x01\x02binary", "binary"),
        (b"\xff\xfe\xfa not utf8", "not UTF-8"),
        (b"name: [unclosed", "malformed YAML"),
        (b"42", "expected a mapping"),
    ],
)
def test_unreadable_files(tmp_path: Path, content: bytes, fragment: str) -> None:
    path = tmp_path / "cell.yaml"
    path.write_bytes(content)
    with pytest.raises(InputError, match=fragment):
        load_cell(path)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such file"):
        load_cell(tmp_path / "nope.yaml")


def test_yaml_tags_are_not_executed(tmp_path: Path) -> None:
    path = tmp_path / "evil.yaml"
    path.write_text("name: !!python/object/apply:os.system ['echo hi']\n")
    with pytest.raises(InputError, match="malformed YAML"):
        load_cell(path)


@pytest.mark.parametrize("path", EXAMPLE_CELLS, ids=lambda p: p.stem)
def test_example_cells_round_trip(path: Path) -> None:
    cell = load_cell(path)
    assert cell_from_text(dump_cell(cell)) == cell


def test_samples_give_duration_bounds(figure_2_1: object) -> None:
    text = (
        "name: c\nrobots:\n  - name: R\n    vertices:\n      - name: v\n        samples:\n"
        "          - {speed: 10, duration: 9.5, energy: 100}\n"
        "          - {speed: 55, duration: 2.0, energy: 60}\n"
        "          - {speed: 100, duration: 1.25, energy: 80}\n"
    )
    cell = cell_from_text(text)
    # bounds: duration at the max limit (100 %) and at the min limit (10 %)
    assert cell.duration_bounds(cell.robots[0].vertices[0]) == (1.25, 9.5)


# -- hostile input (issue 14) ------------------------------------------------------------

MINIMAL = FIXTURES / "valid" / "minimal.yaml"


def _with_robot_model(parameters: str) -> str:
    return (
        "name: c\nrobots:\n  - name: R\n    model:\n      parameters:\n"
        f"{parameters}"
        "    vertices:\n      - {name: v, movement: {min: 1, max: 2}}\n"
    )


def test_alias_bomb_in_free_form_mapping_is_refused() -> None:
    """Nine levels of nine aliases (9**9 nodes) inside model.parameters: refused at once."""
    levels = "        l0: &l0 [x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"        l{k}: &l{k} [{', '.join([f'*l{k - 1}'] * 9)}]\n" for k in range(1, 9)
    )
    with pytest.raises(InputError, match=r"YAML aliases expand the document by \d+ nodes"):
        cell_from_text(_with_robot_model(levels), "bomb.yaml")


def test_modest_aliases_are_still_allowed() -> None:
    text = (
        "name: c\nrobots:\n  - name: R\n    vertices:\n"
        "      - {name: a, movement: &m {min: 1, max: 2}}\n"
        "      - {name: b, movement: *m}\n"
    )
    cell = cell_from_text(text)
    assert cell.robots[0].vertices[1].movement == cell.robots[0].vertices[0].movement


def test_recursive_alias_is_refused() -> None:
    with pytest.raises(InputError, match="refers to itself"):
        cell_from_text("name: c\nrobots: &r [*r]\n", "rec.yaml")


def test_deep_nesting_is_refused() -> None:
    text = "name: c\ndescription: " + "[" * 200 + "]" * 200 + "\n"
    with pytest.raises(InputError, match="nested deeper than"):
        cell_from_text(text, "deep.yaml")


def test_duplicate_key_names_both_lines() -> None:
    text = MINIMAL.read_text() + "safety_gap: 0.0\nsafety_gap: 5.0\n"
    last = len(text.splitlines())
    with pytest.raises(InputError) as info:
        cell_from_text(text, "dup.yaml")
    (problem,) = info.value.problems
    assert problem.path == "safety_gap"
    assert problem.line == last
    assert f"first given on line {last - 1}, again on line {last}" in problem.message


def test_file_over_the_size_limit_is_refused_before_reading(tmp_path: Path) -> None:
    from robocell_cli.cell.load import DEFAULT_MAX_BYTES

    big = tmp_path / "big.yaml"
    with big.open("wb") as handle:  # sparse: no 16 MiB written to disk
        handle.truncate(DEFAULT_MAX_BYTES + 1)
    limit = f"larger than the input limit, 16 MiB \\({DEFAULT_MAX_BYTES:,} bytes\\)"
    with pytest.raises(InputError, match=limit):
        load_cell(big)
    # the limit is a parameter: a small cell over a tiny limit is refused, under it accepted
    size = MINIMAL.stat().st_size
    with pytest.raises(InputError, match="larger than"):
        load_cell(MINIMAL, max_bytes=size - 1)
    assert load_cell(MINIMAL, max_bytes=size).name


@pytest.mark.parametrize(
    ("line", "path"),
    [
        ("cycle_time: yes", "cycle_time"),
        ('cycle_time: "5"', "cycle_time"),
        ("cycle_time: true", "cycle_time"),
        ("safety_gap: '0.5'", "safety_gap"),
        ("description: 12", "description"),
    ],
)
def test_top_level_types_are_strict(line: str, path: str) -> None:
    text = MINIMAL.read_text() + line + "\n"
    with pytest.raises(InputError) as info:
        cell_from_text(text, "t.yaml")
    assert [p.path for p in info.value.problems] == [path]
    assert info.value.problems[0].line == len(text.splitlines())


@pytest.mark.parametrize(
    ("field", "value", "path"),
    [
        ("post_wait", "true", "robots[0].vertices[0].post_wait"),
        ("prior_wait", "1", "robots[0].vertices[0].prior_wait"),
        ("max_stay", '"3"', "robots[0].vertices[0].max_stay"),
    ],
)
def test_vertex_types_are_strict(field: str, value: str, path: str) -> None:
    text = (
        "name: c\nrobots:\n  - name: R\n    vertices:\n"
        f"      - {{name: v, movement: {{min: 1, max: 2}}, {field}: {value}}}\n"
    )
    with pytest.raises(InputError) as info:
        cell_from_text(text, "t.yaml")
    assert [p.path for p in info.value.problems] == [path]
    assert info.value.problems[0].line == 5


def test_integers_are_numbers() -> None:
    cell = cell_from_text(MINIMAL.read_text() + "cycle_time: 5\n")
    assert cell.cycle_time == 5.0


def _the_problem(text: str) -> Problem:
    """The one problem of the cell ``text``."""
    with pytest.raises(InputError) as info:
        cell_from_text(text, "m.yaml")
    (problem,) = info.value.problems
    return problem


def test_robot_model_parameters_are_validated_at_load_time() -> None:
    """Each problem inside ``model.parameters`` is located at its own field (issue 14)."""
    problem = _the_problem(_with_robot_model("        preset: kr210-r2700\n        wings: 2\n"))
    assert problem.path == "robots[0].model.parameters.wings"
    assert "unknown key" in problem.message
    assert (problem.line, problem.column) == (7, 9)  # the key "wings"
    several = (
        "        preset: kr210-r2700\n        standby_power_w: -5\n"
        "        gear_ratio: [100, 100, 0, 100, 100, 100]\n"
    )
    with pytest.raises(InputError) as info:
        cell_from_text(_with_robot_model(several), "m.yaml")
    located = {(p.path, p.line, p.column) for p in info.value.problems}
    assert located == {
        ("robots[0].model.parameters.standby_power_w", 7, 26),
        ("robots[0].model.parameters.gear_ratio[2]", 8, 32),  # the third value, 0
    }
    problem = _the_problem(_with_robot_model("        preset: kr1\n"))
    assert problem.path == "robots[0].model.parameters.preset"
    assert "Input should be 'kr90-r3700', 'kr210-r2700', 'kr300-r2500' or 'kr240-r2900'" in (
        problem.message
    )


def test_preset_of_a_robot_model_is_located() -> None:
    text = (
        "name: c\nrobots:\n  - name: R\n    model: {preset: kr1000}\n"
        "    vertices:\n      - {name: v, movement: {min: 1, max: 2}}\n"
    )
    problem = _the_problem(text)
    assert (problem.path, problem.line, problem.column) == ("robots[0].model.preset", 4, 21)


def test_incomplete_parameters_without_preset_name_the_missing_fields() -> None:
    problem = _the_problem(_with_robot_model("        name: arm\n        payload_kg: 10\n"))
    assert problem.path == "robots[0].model.parameters"
    assert problem.line == 6  # the parameters mapping
    assert "missing field(s) nominal_reach_m, base_height_m" in problem.message


def test_null_robot_parameter_is_refused_at_its_field() -> None:
    problem = _the_problem(
        _with_robot_model("        preset: kr210-r2700\n        tool_radius_m:\n")
    )
    assert problem.path == "robots[0].model.parameters.tool_radius_m"
    assert "give a value or leave the key out" in problem.message
