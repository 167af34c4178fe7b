"""The inline robot parameters of a cell file (``model: {parameters: {...}}``), declared.

:class:`RobotParameters` is the pydantic model of the fields of
:class:`~robocell_cli.physics.model.KukaLikeSpec`: each field's type, unit (in its
description) and constraints, and the one rule across fields (without a preset every field
without a default is given).  It is the one place of these rules: the cell format uses it as
the type of ``parameters`` (so an error is reported at the exact field of the file),
:func:`~robocell_cli.physics.parameters.robot_model_from_dict` validates plain dicts with it
and :func:`~robocell_cli.physics.kuka_like.validate_spec` checks every spec (presets too)
with it.

This module imports pydantic only (no numpy), so loading a cell does not load the physics
numerics.  Units: lengths m, masses kg, joint angles deg (as the field names say), power W,
time s.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, get_args

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    SerializerFunctionWrapHandler,
    ValidationError,
    field_validator,
    model_serializer,
    model_validator,
)

N_JOINTS = 6
"""Joints of the arms the simulator models (A1..A6)."""

N_LINK_MASS_SHARES = 7
"""Entries of ``link_mass_fractions``: the base and the six moving links."""

PresetName = Literal["kr90-r3700", "kr210-r2700", "kr300-r2500", "kr240-r2900"]
"""The robot presets (their data: :mod:`robocell_cli.physics.presets`)."""

PRESET_NAMES: tuple[PresetName, ...] = get_args(PresetName)

MASS_SHARE_TOLERANCE = 1e-6
"""How far the sum of ``link_mass_fractions`` may be from 1 (rounding of written shares)."""

Number = Annotated[float, Field(allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Share = Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)]


PerJointPositive = Annotated[list[Positive], Field(min_length=N_JOINTS, max_length=N_JOINTS)]
"""Six values > 0, A1..A6."""
PerJointNonNegative = Annotated[list[NonNegative], Field(min_length=N_JOINTS, max_length=N_JOINTS)]
"""Six values >= 0, A1..A6."""


def _lower_below_upper(pair: list[float]) -> list[float]:
    if not pair[0] < pair[1]:
        raise ValueError(f"lower limit must be below the upper one, got [{pair[0]}, {pair[1]}]")
    return pair


def _shares_sum_to_one(shares: list[float]) -> list[float]:
    if abs(sum(shares) - 1.0) > MASS_SHARE_TOLERANCE:
        raise ValueError(f"the shares must sum to 1, got {sum(shares):.6f}")
    return shares


LimitPair = Annotated[
    list[Number], Field(min_length=2, max_length=2), AfterValidator(_lower_below_upper)
]
"""``[lower, upper]`` with lower < upper."""

REQUIRED_WITHOUT_PRESET = (
    "name",
    "payload_kg",
    "nominal_reach_m",
    "base_height_m",
    "shoulder_offset_m",
    "upper_arm_m",
    "elbow_offset_m",
    "forearm_m",
    "wrist_m",
    "total_mass_kg",
    "position_limits_deg",
    "max_speed_deg_s",
    "max_acceleration_deg_s2",
    "max_jerk_deg_s3",
    "gear_ratio",
    "torque_constant_nm_per_a",
    "winding_resistance_ohm",
    "rotor_inertia_kg_m2",
    "viscous_friction_nm_s_per_rad",
    "coulomb_friction_nm",
    "standby_power_w",
)
"""The fields of a complete spec (those of ``KukaLikeSpec`` without a default)."""


def _schema_without_nulls(schema: dict[str, Any]) -> None:
    """JSON Schema: a field is a value or absent (``null`` is refused), and without a preset
    the fields of a complete spec are required."""
    for prop in schema.get("properties", {}).values():
        branches = prop.pop("anyOf", None)
        if branches is not None:
            prop.update(next(b for b in branches if b.get("type") != "null"))
        prop.pop("default", None)
    schema["anyOf"] = [{"required": ["preset"]}, {"required": list(REQUIRED_WITHOUT_PRESET)}]


def _field(description: str) -> Any:
    return Field(default=None, description=description)


class RobotParameters(BaseModel):
    """A robot for the physics simulator: a preset with some fields replaced, or a complete
    KUKA-like spec (every field without a default).

    A field left out takes the preset's value, or without a preset the default of
    :class:`~robocell_cli.physics.model.KukaLikeSpec`; ``null`` is refused.  Per-joint
    fields are lists of six values, A1..A6.
    """

    # the configuration of the cell format's models (cell.model.StrictModel, which this
    # lower layer cannot import): unknown keys refused, strict types, immutable
    model_config = ConfigDict(
        extra="forbid",
        strict=True,
        frozen=True,
        defer_build=True,
        json_schema_extra=_schema_without_nulls,
    )

    preset: PresetName | None = _field("Preset to start from; the other fields replace its values.")
    name: Annotated[str, Field(min_length=1)] | None = _field("Robot id.")
    payload_kg: NonNegative | None = _field("Rated payload, kg (information).")
    nominal_reach_m: Positive | None = _field("Data-sheet reach, m (information).")
    base_height_m: Positive | None = _field("Height of the A2 axis above the floor, m.")
    shoulder_offset_m: NonNegative | None = _field("Horizontal offset of A2 from A1, m.")
    upper_arm_m: Positive | None = _field("A2-A3 distance, m.")
    elbow_offset_m: Number | None = _field(
        "Offset of the forearm axis (A4) from A3 along z at zero angles, m (negative: below)."
    )
    forearm_m: Positive | None = _field("A3 to the wrist centre (A5) along the forearm, m.")
    wrist_m: NonNegative | None = _field("Wrist centre to flange, m.")
    total_mass_kg: Positive | None = _field("Mass of the whole robot with its base, kg.")
    link_mass_fractions: (
        Annotated[
            list[NonNegative],
            Field(min_length=N_LINK_MASS_SHARES, max_length=N_LINK_MASS_SHARES),
            AfterValidator(_shares_sum_to_one),
        ]
        | None
    ) = _field("Shares of total_mass_kg of (base, link 1, ..., link 6): 7 values, sum 1.")
    position_limits_deg: (
        Annotated[list[LimitPair], Field(min_length=N_JOINTS, max_length=N_JOINTS)] | None
    ) = _field("Joint position limits [lower, upper] per joint, deg.")
    max_speed_deg_s: PerJointPositive | None = _field("Joint speed limits at 100 %, deg/s.")
    max_acceleration_deg_s2: PerJointPositive | None = _field(
        "Joint acceleration limits at 100 %, deg/s^2."
    )
    max_jerk_deg_s3: PerJointPositive | None = _field("Joint jerk limits at 100 %, deg/s^3.")
    gear_ratio: PerJointPositive | None = _field("Motor speed / joint speed, 1.")
    torque_constant_nm_per_a: PerJointPositive | None = _field(
        "Motor torque per ampere of torque-producing current, N m/A."
    )
    winding_resistance_ohm: PerJointNonNegative | None = _field(
        "Equivalent winding resistance R (copper loss R I^2), ohm."
    )
    rotor_inertia_kg_m2: PerJointNonNegative | None = _field(
        "Motor rotor (and gear input) inertia on the motor side, kg m^2."
    )
    viscous_friction_nm_s_per_rad: PerJointNonNegative | None = _field(
        "Viscous friction coefficient on the joint side, N m s/rad."
    )
    coulomb_friction_nm: PerJointNonNegative | None = _field(
        "Coulomb friction torque on the joint side, N m."
    )
    iron_loss_at_top_speed_w: PerJointNonNegative | None = _field(
        "Motor iron loss at the joint's top speed, W."
    )
    standby_power_w: NonNegative | None = _field(
        "Controller, drives, fans and released brakes with motors on, W."
    )
    regeneration_efficiency: Share | None = _field(
        "Share of the net braking power returned to the grid, 0..1."
    )
    counterbalance_fraction: Share | None = _field(
        "Share of the unloaded A2 gravity torque the balancer carries, 0..1."
    )
    tool_tcp_m: Annotated[list[Number], Field(min_length=3, max_length=3)] | None = _field(
        "Tool centre point in the flange frame [x, y, z], m."
    )
    tool_radius_m: NonNegative | None = _field(
        "Radius of the tool's collision capsule (flange to TCP), m."
    )
    link_radius_scale: Positive | None = _field(
        "Multiplier on the default collision radii (1: a 200 kg class arm), 1."
    )
    inverter_loss_v: NonNegative | None = _field(
        "Inverter loss per ampere of motor current, W/A (an equivalent voltage drop, V)."
    )
    supply_efficiency: Annotated[float, Field(gt=0, le=1, allow_inf_nan=False)] | None = _field(
        "Efficiency of the power supply on the power the drives draw, (0, 1]."
    )
    brake_power_w: NonNegative | None = _field(
        "Power in the idle mode brakes, W (0: no such mode)."
    )
    brake_min_idle_s: NonNegative | None = _field("Shortest wait in the idle mode brakes, s.")
    bus_off_power_w: NonNegative | None = _field(
        "Power in the idle mode bus-off, W (0: no such mode)."
    )
    bus_off_min_idle_s: NonNegative | None = _field("Shortest wait in the idle mode bus-off, s.")
    payload_gyration_radius_m: NonNegative | None = _field(
        "Radius of gyration of the payload about its centre of mass, m (0: a point mass)."
    )

    @field_validator("*", mode="before")
    @classmethod
    def _not_null(cls, value: Any) -> Any:
        if value is None:
            raise ValueError("give a value or leave the key out")
        return value

    @model_validator(mode="after")
    def _complete_without_preset(self) -> RobotParameters:
        if self.preset is None:
            missing = [name for name in REQUIRED_WITHOUT_PRESET if name not in self.given]
            if missing:
                raise ValueError(
                    f"missing field(s) {', '.join(missing)} (or give 'preset' to start "
                    "from a preset)"
                )
        return self

    @model_serializer(mode="wrap")
    def _given_only(self, handler: SerializerFunctionWrapHandler) -> dict[str, Any]:
        """Dumps hold the given fields only (a left-out field is not ``null``), so a dumped
        cell validates again, as the loop and the command simulator's protocol need."""
        data: dict[str, Any] = handler(self)
        return {name: value for name, value in data.items() if name in self.model_fields_set}

    @property
    def given(self) -> frozenset[str]:
        """The fields given (not left out), ``preset`` included."""
        return frozenset(self.model_fields_set)

    def spec_values(self) -> dict[str, Any]:
        """The given fields but ``preset``, with lists as tuples (``KukaLikeSpec``'s types)."""
        return {name: _as_tuples(getattr(self, name)) for name in sorted(self.given - {"preset"})}


def _as_tuples(value: Any) -> Any:
    if isinstance(value, list):
        return tuple(_as_tuples(v) for v in value)
    return value


def _as_lists(value: Any) -> Any:
    if isinstance(value, tuple | list):
        return [_as_lists(v) for v in value]
    return value


def parse_parameters(data: Any, where: str = "robot model") -> RobotParameters:
    """Validate plain data (a cell file's ``parameters`` or a spec's fields as a dict).

    Tuples are read as lists (a spec holds tuples; the cell format, lists).

    Raises
    ------
    ValueError
        One line naming ``where`` and every bad field with what is wrong.
    """
    if not isinstance(data, dict):
        raise ValueError(f"{where} must be a mapping, got {type(data).__name__}")
    try:
        return RobotParameters.model_validate({k: _as_lists(v) for k, v in data.items()})
    except ValidationError as exc:
        raise ValueError(f"{where}: {describe_errors(exc)}") from None


def describe_errors(exc: ValidationError) -> str:
    """The errors of a validation of :class:`RobotParameters` as ``field[k]: what; ...``."""
    parts = []
    for err in exc.errors():
        path = ""
        for part in err["loc"]:
            path += f"[{part}]" if isinstance(part, int) else (f".{part}" if path else str(part))
        message = str(err["msg"]).removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            message = f"unknown key; known: {', '.join(RobotParameters.model_fields)}"
        elif err["type"] not in ("missing", "value_error") and not isinstance(
            err["input"], dict | list
        ):
            message += f", got {err['input']!r}"
        parts.append(f"{path}: {message}" if path else message)
    return "; ".join(parts)
