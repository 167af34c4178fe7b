"""A cell file's URDF robots, their drives and the cell's obstacles, declared (pydantic only).

``model: {urdf: {...}, drives: {...}, controller_angles: {...}}`` describes a real robot by its
URDF (kinematics, inertials, collision meshes) and the drive train the URDF does not hold
(gear ratios, motor constants, friction, standby and idle-mode powers: a preset's or given
per joint); ``obstacles`` are fixed boxes and meshes of the cell.  Paths in the file are
relative to the cell file's directory (the validation context's ``base_dir``, the current
directory without one).  Each URDF is read at load time with the standard library
(:mod:`~robocell_cli.physics.urdf_outline`): a missing file or mesh, a package path that does
not resolve, a joint or frame the URDF does not have is an error located in the cell file,
whether or not the optional extra ``robocell[urdf]`` (Pinocchio, coal) is installed.

Units: lengths m, masses kg, angles deg, power W, time s (as the field names say).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    ValidationInfo,
    field_validator,
    model_validator,
)

from robocell_cli.physics.robot_parameters import PresetName
from robocell_cli.physics.urdf_outline import (
    UrdfOutline,
    UrdfOutlineError,
    missing_meshes,
    read_outline,
)

MAX_JOINTS = 12
"""Most actuated joints of one robot (a 7-axis arm on a track has 8)."""

Number = Annotated[float, Field(allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Share = Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)]
Text = Annotated[str, Field(min_length=1, max_length=1000)]
PerJointPositive = Annotated[list[Positive], Field(min_length=1, max_length=MAX_JOINTS)]
PerJointNonNegative = Annotated[list[NonNegative], Field(min_length=1, max_length=MAX_JOINTS)]
Vector3 = Annotated[list[Number], Field(min_length=3, max_length=3)]

PER_JOINT_DRIVE_FIELDS = (
    "max_speed_deg_s",
    "max_acceleration_deg_s2",
    "max_jerk_deg_s3",
    "gear_ratio",
    "torque_constant_nm_per_a",
    "winding_resistance_ohm",
    "rotor_inertia_kg_m2",
    "viscous_friction_nm_s_per_rad",
    "coulomb_friction_nm",
    "iron_loss_at_top_speed_w",
)
"""The drive fields with one value per joint."""

REQUIRED_DRIVE_FIELDS = (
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
"""The drive fields a robot needs from its preset or the file (``max_speed_deg_s`` may come
from the URDF's joint velocity limits)."""


class _Strict(BaseModel):
    # the cell format's configuration (cell.model.StrictModel, which this lower layer
    # cannot import): unknown keys refused, strict types, immutable
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True, defer_build=True)


def base_dir(info: ValidationInfo) -> Path:
    """The directory a cell file's relative paths start from (validation context)."""
    context = info.context if isinstance(info.context, dict) else {}
    value = context.get("base_dir")
    return Path(value) if value is not None else Path.cwd()


def resolved(path: str, info: ValidationInfo) -> Path:
    """``path`` of a cell file, absolute (relative ones from the cell file's directory)."""
    candidate = Path(path).expanduser()
    return candidate if candidate.is_absolute() else base_dir(info) / candidate


class UrdfTcp(_Strict):
    """The tool centre point: a URDF link or frame and an offset in it."""

    frame: Text | None = Field(
        default=None, description="URDF link or frame of the TCP (default: the chain's last link)."
    )
    offset_m: Vector3 = Field(
        default_factory=lambda: [0.0, 0.0, 0.0], description="TCP in that frame, m."
    )


class DataSheetMass(_Strict):
    """Link masses from a data sheet: the moving links rescaled to its moving mass."""

    total_moving_mass_kg: Positive = Field(
        description="Mass of the moving links (the robot less its fixed base), kg."
    )
    fractions: dict[Text, Share] | None = Field(
        default=None,
        description="Share of the moving mass per link (default: in proportion to the URDF's "
        "own link masses).",
    )


class UrdfSource(_Strict):
    """A robot's URDF: the file, its ROS packages, the actuated joints, TCP, collision, mass."""

    file: Text = Field(description="The URDF file (relative to the cell file).")
    packages: dict[Text, Text] = Field(
        default_factory=dict,
        description="Directory of each ROS package a package:// URI names (relative to the "
        "cell file).",
    )
    joints: Annotated[list[Text], Field(min_length=1, max_length=MAX_JOINTS)] | None = Field(
        default=None,
        description="The actuated joints in the controller's order (default: every movable "
        "joint of the URDF, in file order); others are locked at 0.",
    )
    tcp: UrdfTcp = Field(default_factory=UrdfTcp)
    collision: Literal["hulls", "meshes"] = Field(
        default="hulls",
        description="hulls: the convex hull of each collision mesh (fast); meshes: the meshes.",
    )
    inertials: Literal["urdf"] | DataSheetMass = Field(
        default="urdf",
        description="urdf: the URDF's link inertials; or a data sheet's moving mass.",
    )

    _outline: UrdfOutline | None = PrivateAttr(default=None)
    _package_dirs: dict[str, Path] = PrivateAttr(default_factory=dict)

    # Paths are stored absolute once validated: a cell validated again later (after the
    # measurements, in a batch worker) has no cell file to start from.
    @field_validator("file")
    @classmethod
    def _file_readable(cls, value: str, info: ValidationInfo) -> str:
        path = resolved(value, info)
        try:
            read_outline(path)
        except UrdfOutlineError as exc:
            raise ValueError(str(exc)) from None
        return str(path)

    @field_validator("packages")
    @classmethod
    def _packages_exist(cls, value: dict[str, str], info: ValidationInfo) -> dict[str, str]:
        out = {}
        for name, directory in value.items():
            path = resolved(directory, info)
            if not path.is_dir():
                raise ValueError(f"package {name!r}: directory {str(path)!r} does not exist")
            out[name] = str(path)
        return out

    @model_validator(mode="after")
    def _against_the_urdf(self) -> UrdfSource:
        outline = read_outline(Path(self.file))
        packages = {name: Path(d) for name, d in self.packages.items()}
        problems = missing_meshes(outline, packages)
        movable = outline.movable_joints
        for name in self.joints or []:
            if name not in movable:
                problems.append(
                    f"joint {name!r} is not a movable joint of {outline.file.name} "
                    f"(its joints: {', '.join(movable) or 'none'})"
                )
        if self.joints is not None and len(set(self.joints)) != len(self.joints):
            problems.append(f"joints are listed twice: {self.joints}")
        if not (self.joints or movable):
            problems.append(f"{outline.file.name} has no movable joint")
        if self.tcp.frame is not None and self.tcp.frame not in outline.links:
            problems.append(
                f"TCP frame {self.tcp.frame!r} is not a link of {outline.file.name} "
                f"(its links: {', '.join(outline.links)})"
            )
        if isinstance(self.inertials, DataSheetMass):
            for link in self.inertials.fractions or {}:
                if link not in outline.links:
                    problems.append(f"inertials: {link!r} is not a link of {outline.file.name}")
        if problems:
            raise ValueError("; ".join(problems))
        self._outline = outline
        self._package_dirs = packages
        return self

    @property
    def outline(self) -> UrdfOutline:
        """What the URDF declares (read at validation)."""
        assert self._outline is not None, "a validated UrdfSource has its outline"
        return self._outline

    @property
    def urdf_path(self) -> Path:
        """The URDF file, absolute."""
        return self.outline.file

    @property
    def package_dirs(self) -> dict[str, Path]:
        """Each package's directory, absolute."""
        return dict(self._package_dirs)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The actuated joints in the controller's order."""
        return tuple(self.joints) if self.joints is not None else self.outline.movable_joints


def _drive_field(description: str) -> Any:
    return Field(default=None, description=description)


class Drives(_Strict):
    """A URDF robot's drive train and controller: a preset's values, some replaced, or all
    given.  Per-joint fields have one value per actuated joint, in the controller's order."""

    preset: PresetName | None = _drive_field(
        "Preset whose drives to take (its six joints' values: for a six-joint URDF)."
    )
    max_speed_deg_s: PerJointPositive | None = _drive_field(
        "Joint speed limits at 100 %, deg/s (default: the URDF's velocity limits)."
    )
    max_acceleration_deg_s2: PerJointPositive | None = _drive_field(
        "Joint acceleration limits at 100 %, deg/s^2."
    )
    max_jerk_deg_s3: PerJointPositive | None = _drive_field("Joint jerk limits, deg/s^3.")
    gear_ratio: PerJointPositive | None = _drive_field("Motor speed / joint speed, 1.")
    torque_constant_nm_per_a: PerJointPositive | None = _drive_field(
        "Motor torque constant, N m/A."
    )
    winding_resistance_ohm: PerJointNonNegative | None = _drive_field(
        "Equivalent winding resistance R (copper loss R I^2), ohm."
    )
    rotor_inertia_kg_m2: PerJointNonNegative | None = _drive_field(
        "Rotor (and gear input) inertia on the motor side, kg m^2."
    )
    viscous_friction_nm_s_per_rad: PerJointNonNegative | None = _drive_field(
        "Viscous friction on the joint side, N m s/rad."
    )
    coulomb_friction_nm: PerJointNonNegative | None = _drive_field(
        "Coulomb friction on the joint side, N m."
    )
    iron_loss_at_top_speed_w: PerJointNonNegative | None = _drive_field(
        "Motor iron loss at the joint's top speed, W."
    )
    standby_power_w: NonNegative | None = _drive_field(
        "Controller, drives, fans and released brakes with motors on, W."
    )
    regeneration_efficiency: Share | None = _drive_field(
        "Share of braking power returned to the grid (0: burnt in the brake resistor)."
    )
    inverter_loss_v: NonNegative | None = _drive_field("Inverter loss per ampere, W/A.")
    supply_efficiency: Annotated[float, Field(gt=0, le=1, allow_inf_nan=False)] | None = (
        _drive_field("Efficiency of the power supply, (0, 1].")
    )
    brake_power_w: NonNegative | None = _drive_field("Power in the idle mode brakes, W.")
    brake_min_idle_s: NonNegative | None = _drive_field("Shortest wait in brakes, s.")
    bus_off_power_w: NonNegative | None = _drive_field("Power in the idle mode bus-off, W.")
    bus_off_min_idle_s: NonNegative | None = _drive_field("Shortest wait in bus-off, s.")
    payload_gyration_radius_m: NonNegative | None = _drive_field(
        "Radius of gyration of the payload about its centre of mass, m (0: a point mass)."
    )

    def problems(self, n_joints: int, urdf_has_speeds: bool) -> list[str]:
        """What is missing or of the wrong length for a robot of ``n_joints`` joints."""
        out = []
        given = self.model_fields_set
        for name in PER_JOINT_DRIVE_FIELDS:
            values = getattr(self, name)
            if values is not None and len(values) != n_joints:
                out.append(f"{name} has {len(values)} values; the robot has {n_joints} joints")
        if self.preset is not None and n_joints != 6:
            lacking = [f for f in PER_JOINT_DRIVE_FIELDS[1:-1] if f not in given]
            if lacking:
                out.append(
                    f"preset {self.preset!r} has drives for 6 joints, the robot has {n_joints}: "
                    f"give {', '.join(lacking)}"
                )
        if self.preset is None:
            lacking = [f for f in REQUIRED_DRIVE_FIELDS if f not in given]
            if lacking:
                out.append(f"without a preset give {', '.join(lacking)}")
        if self.preset is None and not urdf_has_speeds and "max_speed_deg_s" not in given:
            out.append("the URDF has no velocity limits: give max_speed_deg_s")
        return out


class ControllerAngle(_Strict):
    """How a controller's joint value maps to the URDF's: ``urdf = sign * value + offset``."""

    sign: Literal[1, -1] = 1
    offset_deg: Number = 0.0


class ObstaclePose(_Strict):
    """Where an obstacle stands: its frame's origin (m) and roll, pitch, yaw (deg, XYZ fixed
    axes, as URDF's rpy) in the cell frame."""

    x: Number = 0.0
    y: Number = 0.0
    z: Number = 0.0
    roll: Number = 0.0
    pitch: Number = 0.0
    yaw: Number = 0.0


class Obstacle(_Strict):
    """A fixed obstacle of the cell (fixture, fence, conveyor): a box or a mesh."""

    name: Annotated[str, Field(min_length=1, max_length=200)]
    box: Annotated[list[Positive], Field(min_length=3, max_length=3)] | None = Field(
        default=None, description="Full extents along x, y, z of its frame (centred), m."
    )
    mesh: Text | None = Field(
        default=None, description="A mesh file (STL, DAE, OBJ; relative to the cell file)."
    )
    pose: ObstaclePose = Field(default_factory=ObstaclePose)

    @field_validator("mesh")
    @classmethod
    def _mesh_exists(cls, value: str | None, info: ValidationInfo) -> str | None:
        if value is None:
            return None
        path = resolved(value, info)
        if not path.is_file():
            raise ValueError(f"mesh file {str(path)!r} does not exist")
        return str(path)  # absolute once validated, as a URDF's file

    @model_validator(mode="after")
    def _one_shape(self) -> Obstacle:
        if (self.box is None) == (self.mesh is None):
            raise ValueError("give exactly one of box or mesh")
        return self

    @property
    def mesh_path(self) -> Path | None:
        """The mesh file, absolute (``None`` for a box)."""
        return Path(self.mesh) if self.mesh is not None else None
