"""Robot models from plain data: a cell file's inline parameters (optionally on top of a
preset) or a preset name.

The rules of the fields are declared once, in
:class:`~robocell_cli.physics.robot_parameters.RobotParameters`; this module only turns
validated parameters into a :class:`~robocell_cli.physics.model.RobotModel`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import MISSING, fields, replace
from typing import Any

from robocell_cli.physics.kuka_like import build_kuka_like_robot
from robocell_cli.physics.model import KukaLikeSpec, RobotModel
from robocell_cli.physics.presets import preset, preset_spec
from robocell_cli.physics.robot_parameters import (
    REQUIRED_WITHOUT_PRESET,
    RobotParameters,
    parse_parameters,
)


def robot_model_from_dict(data: Mapping[str, Any] | RobotParameters) -> RobotModel:
    """Build a robot model from a plain dict (e.g. a cell file's inline robot).

    Two forms are accepted:

    * ``{"preset": "kr210-r2700", <field>: <value>, ...}``: the preset with some fields
      replaced (e.g. ``standby_power_w``, ``max_speed_deg_s``);
    * a complete spec: every field of :class:`KukaLikeSpec` without a default.

    The fields are those of :class:`RobotParameters` (the names of :class:`KukaLikeSpec`);
    per-joint fields are lists of six numbers, ``position_limits_deg`` a list of six
    ``[lower, upper]`` pairs.

    Parameters
    ----------
    data
        The mapping, or parameters already validated (a cell's ``model.parameters``).

    Returns
    -------
    RobotModel
        The built model.

    Raises
    ------
    ValueError
        On an unknown preset or key, a missing field, a wrongly sized list, a non-number
        or a value outside its range; one line naming every bad field.
    """
    if isinstance(data, RobotParameters):
        parameters = data
    else:
        plain = dict(data) if isinstance(data, Mapping) else data
        where = "robot model"
        if isinstance(plain, dict):
            where = f"robot model {plain.get('name', plain.get('preset', '?'))!r}"
        parameters = parse_parameters(plain, where)
    values = parameters.spec_values()
    if parameters.preset is not None:
        spec = replace(preset_spec(parameters.preset), **values)
    else:
        spec = KukaLikeSpec(**values)
    return build_kuka_like_robot(spec)


def resolve_robot_model(model: str | Mapping[str, Any] | RobotModel) -> RobotModel:
    """A model from a preset name, an inline dict or a model (returned as is).

    Raises
    ------
    ValueError
        As :func:`preset` or :func:`robot_model_from_dict`.
    """
    if isinstance(model, RobotModel):
        return model
    if isinstance(model, str):
        return preset(model)
    return robot_model_from_dict(model)


def _bounds(schema: dict[str, Any]) -> str:
    rules = []
    for key, sign in (
        ("exclusiveMinimum", ">"),
        ("minimum", ">="),
        ("exclusiveMaximum", "<"),
        ("maximum", "<="),
    ):
        if key in schema:
            rules.append(f"{sign} {schema[key]}")
    return ", ".join(rules)


def _kind(schema: dict[str, Any]) -> tuple[str, str]:
    """(type, constraints) of a property of the JSON Schema, in words."""
    if schema.get("type") != "array":
        if "enum" in schema:
            return "string", "one of " + ", ".join(f"`{v}`" for v in schema["enum"])
        if schema.get("minLength"):
            return schema["type"], "non-empty"
        return schema["type"], _bounds(schema)
    size = schema["minItems"]
    if schema["items"].get("type") == "array":
        return f"list of {size} [lower, upper] pairs", "lower < upper"
    inner_type, inner_rules = _kind(schema["items"])
    return f"list of {size} {inner_type}s", inner_rules


def parameters_table() -> str:
    """The fields of :class:`RobotParameters` as the Markdown table of ``docs/physics.md``
    (key, type, default without a preset, constraints, meaning with the unit).

    A test keeps the page equal to this table.
    """
    defaults = {
        f.name: f.default
        for f in fields(KukaLikeSpec)
        if f.default is not MISSING and f.name not in REQUIRED_WITHOUT_PRESET
    }
    rows = [
        "| key | type | default (no preset) | constraints | meaning, unit |",
        "|---|---|---|---|---|",
    ]
    properties = RobotParameters.model_json_schema()["properties"]
    for name, schema in properties.items():
        kind, rules = _kind(schema)
        if name == "link_mass_fractions":
            rules += ", sum 1"
        if name == "preset":
            default = "-"
        elif name in REQUIRED_WITHOUT_PRESET:
            default = "required"
        else:
            value = defaults[name]
            default = f"`{list(value) if isinstance(value, tuple) else value}`"
        rows.append(f"| `{name}` | {kind} | {default} | {rules or '-'} | {schema['description']} |")
    return "\n".join(rows) + "\n"
