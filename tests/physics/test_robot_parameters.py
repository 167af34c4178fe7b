"""The declared inline robot parameters (physics/robot_parameters.py): the fields match the
spec dataclass, one place of the rules (the presets and validate_spec use it), the JSON
Schema, the docs table, and that loading a cell does not load the physics numerics."""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path
from typing import Any

import pytest
import yaml

from robocell_cli.cell.load import cell_from_text, dump_cell, load_cell
from robocell_cli.cell.model import Cell
from robocell_cli.physics.kuka_like import validate_spec
from robocell_cli.physics.model import KukaLikeSpec
from robocell_cli.physics.parameters import parameters_table, robot_model_from_dict
from robocell_cli.physics.presets import PRESET_DATA, preset, preset_spec
from robocell_cli.physics.robot_parameters import (
    PRESET_NAMES,
    REQUIRED_WITHOUT_PRESET,
    RobotParameters,
    parse_parameters,
)
from tests.conftest import example
from tests.test_api import _modules_after

ROOT = Path(__file__).resolve().parents[2]


def test_fields_are_the_spec_fields_and_the_preset() -> None:
    spec_fields = [f.name for f in dataclasses.fields(KukaLikeSpec)]
    assert set(RobotParameters.model_fields) == {"preset", *spec_fields}


def test_required_fields_are_the_spec_fields_without_a_default() -> None:
    # derived independently from the dataclass: the fields it cannot be built without
    without_default = [
        f.name
        for f in dataclasses.fields(KukaLikeSpec)
        if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
    ]
    assert list(REQUIRED_WITHOUT_PRESET) == without_default


def test_preset_names_are_the_preset_data() -> None:
    assert list(PRESET_NAMES) == list(PRESET_DATA)


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_every_preset_passes_the_declared_rules(name: str) -> None:
    spec = preset_spec(name)
    parameters = parse_parameters(dataclasses.asdict(spec))
    # the spec read back field by field is the same spec
    assert KukaLikeSpec(**parameters.spec_values()) == spec


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"total_mass_kg": -1.0}, "total_mass_kg: Input should be greater than 0, got -1.0"),
        ({"gear_ratio": (1.0,) * 5}, "gear_ratio: List should have at least 6 items"),
        ({"tool_radius_m": float("inf")}, "tool_radius_m: Input should be a finite number"),
        (
            {"position_limits_deg": ((-1.0, 1.0),) * 5 + ((3.0, 3.0),)},
            r"position_limits_deg\[5\]: lower limit must be below the upper one",
        ),
    ],
)
def test_validate_spec_uses_the_same_rules(change: dict[str, Any], message: str) -> None:
    spec = dataclasses.replace(preset_spec("kr210-r2700"), **change)
    with pytest.raises(ValueError, match=rf"^robot 'kr210-r2700': {message}"):
        validate_spec(spec)


def test_every_problem_is_reported_at_once() -> None:
    with pytest.raises(ValueError) as info:
        robot_model_from_dict(
            {"preset": "kr210-r2700", "standby_power_w": -1, "wings": 2, "gear_ratio": [1, 2]}
        )
    text = str(info.value)
    assert "\n" not in text
    for fragment in ("standby_power_w: ", "wings: unknown key", "gear_ratio: List"):
        assert fragment in text


def test_integers_are_numbers_and_booleans_are_not() -> None:
    assert parse_parameters({"preset": "kr90-r3700", "standby_power_w": 400}).standby_power_w == 400
    with pytest.raises(ValueError, match="standby_power_w: Input should be a valid number"):
        parse_parameters({"preset": "kr90-r3700", "standby_power_w": False})


def test_schema_describes_the_parameters() -> None:
    schema = Cell.model_json_schema(by_alias=True)
    ref = schema["$defs"]["RobotModelRef"]["properties"]["parameters"]["anyOf"][0]["$ref"]
    parameters = schema["$defs"][ref.rsplit("/", 1)[1]]
    assert parameters["additionalProperties"] is False
    props = parameters["properties"]
    assert set(props) == set(RobotParameters.model_fields)
    # a value or absent: no field admits null
    assert all("null" not in json.dumps(p) for p in props.values())
    assert props["preset"]["enum"] == list(PRESET_NAMES)
    assert props["total_mass_kg"] == {
        "description": "Mass of the whole robot with its base, kg.",
        "exclusiveMinimum": 0,
        "title": "Total Mass Kg",
        "type": "number",
    }
    speed = props["max_speed_deg_s"]
    assert (speed["minItems"], speed["maxItems"], speed["items"]["exclusiveMinimum"]) == (6, 6, 0)
    assert parameters["anyOf"] == [
        {"required": ["preset"]},
        {"required": list(REQUIRED_WITHOUT_PRESET)},
    ]
    # every description names a unit or a range
    for name, prop in props.items():
        if name not in ("preset", "name"):
            assert re.search(
                r", (m|kg|deg\S*|W|W/A .*|s|N m\S*|ohm|kg m\^2|1|0\.\.1|\(0, 1\])",
                prop["description"],
            ), name


@pytest.mark.parametrize("page", ["physics.md", "cell-format.md"])
def test_docs_table_is_the_generated_one(page: str) -> None:
    assert parameters_table() in (ROOT / "docs" / page).read_text()


def test_docs_examples_are_valid_robot_models() -> None:
    page = (ROOT / "docs" / "physics.md").read_text()
    section = page[page.index("### Robot models in cell files") :]
    block = section[section.index("```yaml") + len("```yaml") : section.index("```\n", 10)]
    models = [doc["model"] for doc in yaml.safe_load_all(block)]
    assert len(models) == 3
    for model in models:
        text = yaml.safe_dump(
            {
                "name": "c",
                "robots": [
                    {
                        "name": "R",
                        "model": model,
                        "vertices": [{"name": "v", "movement": {"min": 1, "max": 2}}],
                    }
                ],
            }
        )
        ref = cell_from_text(text).robots[0].model
        assert ref is not None
        robot = preset(ref.preset) if ref.preset else robot_model_from_dict(ref.parameters or {})
        assert robot.name in ("kr210-r2700", "kr210-slow-standby", "my-arm")


def test_dumped_cell_keeps_an_override_equal_to_the_spec_default() -> None:
    """An override is kept even where it equals KukaLikeSpec's default (0.12 m here, the
    preset's own value being 0.3 m in cells/physics-turntable.yaml's override)."""
    cell = load_cell(example("physics-turntable"))
    ref = cell.robots[0].model
    assert ref is not None and ref.parameters is not None
    changed = ref.parameters.model_copy(update={"tool_radius_m": 0.12})
    robots = [
        cell.robots[0].model_copy(update={"model": ref.model_copy(update={"parameters": changed})}),
        *cell.robots[1:],
    ]
    again = cell_from_text(dump_cell(cell.model_copy(update={"robots": robots})))
    dumped = again.robots[0].model
    assert dumped is not None and dumped.parameters is not None
    assert dumped.parameters.tool_radius_m == 0.12
    assert dumped.parameters.given == {"preset", "tool_radius_m"}


def test_loading_a_physics_cell_imports_no_numerics() -> None:
    modules = _modules_after(
        "from robocell_cli.cell.load import load_cell\nload_cell('cells/physics-turntable.yaml')"
    )
    assert "numpy" not in modules
    assert {m for m in modules if m.startswith("robocell_cli.physics")} == {
        "robocell_cli.physics",
        "robocell_cli.physics.hardware",
        "robocell_cli.physics.robot_parameters",
        "robocell_cli.physics.urdf_outline",
    }


def test_a_dumped_cell_validates_again_with_the_given_fields_only() -> None:
    """model_dump (the loop's rebuild, the command simulator's protocol) holds the given
    parameters only, no nulls, and validates to the same cell."""
    cell = load_cell(example("physics-turntable"))
    for mode in ("python", "json"):
        data = cell.model_dump(mode=mode, by_alias=True)
        assert data["robots"][0]["model"]["parameters"] == {
            "preset": "kr240-r2900",
            "tool_radius_m": 0.3,
        }
        assert Cell.model_validate(data) == cell
