"""Robot model types: the explicit 6-axis arm the simulator works from, and its compact spec.

A :class:`RobotModel` is the complete, explicit description: a kinematic chain (joint
origins and axes), link inertials, joint limits, drive-train parameters (gear ratio, motor
torque constant, winding resistance, rotor inertia, friction, iron losses), the
controller's standby power, losses and idle modes, and the collision capsules.  A
:class:`KukaLikeSpec` is the compact description (a handful of lengths, a total mass,
per-joint limits and drive values) that
:func:`~robocell_cli.physics.kuka_like.build_kuka_like_robot` turns into a model.  This
module holds types only (its one physics import is the joint count of
:mod:`~robocell_cli.physics.robot_parameters`), so every other module can import it.

Conventions (KUKA-like, see ``docs/physics.md``)
------------------------------------------------
* The robot frame has its origin on the floor on axis A1, x forward, z up.
* At all-zero joint angles the arm is stretched horizontally along +x; every link frame
  is then parallel to the robot frame.
* A1 turns about -z (positive = clockwise seen from above, as on a KUKA), A2 and A3 about
  +y (A2 = -90 deg: upper arm vertical), A4 and A6 about -x, A5 about +y.
* Lengths in m, masses in kg, angles in the public API in degrees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from robocell_cli.physics.robot_parameters import N_JOINTS

Vector3 = tuple[float, float, float]
Six = tuple[float, float, float, float, float, float]
Inertia6 = tuple[float, float, float, float, float, float]

STANDARD_GRAVITY_M_S2 = 9.80665

BRAKES = "brakes"
"""Idle mode: motors off and brakes applied, drives powered."""
BUS_OFF = "bus-off"
"""Idle mode: brakes applied and the drive bus switched off."""


class RigidBody(Protocol):
    """Kinematics and rigid-body dynamics from another source than the built-in chain (a
    URDF through Pinocchio, :mod:`robocell_cli.physics.urdf`): any number of joints, joint
    frames rotated at zero.  Arrays are ``(N, n_joints)``, angles rad, SI units."""

    @property
    def n_joints(self) -> int:
        """Actuated joints."""
        ...

    def inverse_dynamics(
        self,
        q_rad: NDArray[np.float64],
        qd_rad_s: NDArray[np.float64],
        qdd_rad_s2: NDArray[np.float64],
        *,
        payload_kg: float = 0.0,
        payload_com_m: tuple[float, float, float] = (0.0, 0.0, 0.0),
        payload_inertia_kg_m2: NDArray[np.float64] | None = None,
        gravity_m_s2: float = STANDARD_GRAVITY_M_S2,
    ) -> NDArray[np.float64]:
        """``(N, n)`` torques each joint applies (links and a payload at the TCP), N m."""
        ...

    def tcp_positions(self, q_rad: NDArray[np.float64]) -> NDArray[np.float64]:
        """``(N, 3)`` tool centre points in the robot frame, m."""
        ...


@dataclass(frozen=True)
class Capsule:
    """A collision capsule fixed to one body: the segment ``start``-``end`` swept by a ball.

    Attributes
    ----------
    start_m, end_m
        Segment end points in the body's frame, m.
    radius_m
        Ball radius, m.
    """

    start_m: Vector3
    end_m: Vector3
    radius_m: float


@dataclass(frozen=True)
class JointSpec:
    """One revolute joint with its drive train.

    Attributes
    ----------
    name
        Joint name (``A1`` ... ``A6``).
    origin_m
        Position of the joint (origin of its child link's frame) in the parent link's
        frame, m.
    axis
        Unit rotation axis in the child link's frame (equal to the parent's at q = 0).
    position_limits_deg
        (lower, upper) joint position limits, deg.
    max_speed_deg_s, max_acceleration_deg_s2, max_jerk_deg_s3
        Joint speed, acceleration and jerk limits at 100 % override.
    gear_ratio
        Motor speed / joint speed.
    torque_constant_nm_per_a
        Motor torque per ampere of torque-producing current.
    winding_resistance_ohm
        Equivalent resistance R with copper loss = R * I**2 (I the torque-producing
        current; for a three-phase PMSM R = 1.5 * phase resistance with I the peak value).
    rotor_inertia_kg_m2
        Motor rotor (plus gear input) inertia on the motor side.
    viscous_friction_nm_s_per_rad
        Viscous friction coefficient on the joint side.
    coulomb_friction_nm
        Coulomb friction torque on the joint side.
    iron_loss_at_top_speed_w
        Motor iron loss at the motor speed of the joint's top speed, W: half hysteresis
        (proportional to the motor speed), half eddy currents (to its square).
    """

    name: str
    origin_m: Vector3
    axis: Vector3
    position_limits_deg: tuple[float, float]
    max_speed_deg_s: float
    max_acceleration_deg_s2: float
    max_jerk_deg_s3: float
    gear_ratio: float
    torque_constant_nm_per_a: float
    winding_resistance_ohm: float
    rotor_inertia_kg_m2: float
    viscous_friction_nm_s_per_rad: float
    coulomb_friction_nm: float
    iron_loss_at_top_speed_w: float = 0.0


@dataclass(frozen=True)
class IdleModeSpec:
    """A power-saving mode the controller offers while the robot waits.

    Attributes
    ----------
    name
        ``brakes`` (motors off, brakes applied, drives powered) or ``bus-off`` (the drive
        bus switched off as well).
    power_w
        Grid power in the mode, W.
    min_idle_s
        Shortest wait in which the mode can be entered and left again (braking, releasing
        and the drives' start-up), s; during a shorter wait the robot stays motors-on.
    """

    name: str
    power_w: float
    min_idle_s: float


@dataclass(frozen=True)
class LinkSpec:
    """A moving link's inertial and collision data, in its own frame.

    Attributes
    ----------
    name
        Link name.
    mass_kg
        Link mass.
    com_m
        Centre of mass in the link frame, m.
    inertia_kg_m2
        Inertia tensor about the centre of mass in the link frame, as
        (ixx, iyy, izz, ixy, ixz, iyz), kg m^2.
    capsules
        Collision capsules in the link frame.
    """

    name: str
    mass_kg: float
    com_m: Vector3
    inertia_kg_m2: Inertia6
    capsules: tuple[Capsule, ...] = ()


@dataclass(frozen=True)
class KukaLikeSpec:
    """Compact description of a KUKA-like 6-axis arm (the preset and cell-file format).

    Every per-joint field is a 6-tuple in joint order A1..A6.

    Attributes
    ----------
    name
        Robot id.
    payload_kg
        Rated payload (information; the payload of a motion is an argument of the
        simulation).
    nominal_reach_m
        Data-sheet reach (information; the geometry determines the real reach).
    base_height_m
        Height of the A2 axis above the floor.
    shoulder_offset_m
        Horizontal offset of A2 from A1.
    upper_arm_m
        A2-A3 distance.
    elbow_offset_m
        Offset of the forearm axis (A4) from A3, along z at q = 0 (negative: below).
    forearm_m
        A3 to wrist centre (A5) along the forearm axis.
    wrist_m
        Wrist centre to flange.
    total_mass_kg
        Mass of the whole robot including its base (data sheet).
    link_mass_fractions
        Share of ``total_mass_kg`` of (base, link 1, ..., link 6); must sum to 1.
    position_limits_deg
        (lower, upper) per joint, deg.
    max_speed_deg_s, max_acceleration_deg_s2, max_jerk_deg_s3
        Per-joint limits at 100 %.
    gear_ratio, torque_constant_nm_per_a, winding_resistance_ohm, rotor_inertia_kg_m2,
    viscous_friction_nm_s_per_rad, coulomb_friction_nm
        Per-joint drive-train values, see :class:`JointSpec`.
    standby_power_w
        Controller, drives, fans and released brakes with motors on, W.
    regeneration_efficiency
        Share of the net braking power on the shared DC bus returned to the grid (0: all
        of it is burnt in the brake resistor, as on a KR C4 without regenerative supply).
    counterbalance_fraction
        Share of the unloaded arm's gravity torque on A2 (taken at the reference pose of
        A3..A6) that the A2 balancer spring carries, 0..1.
    tool_tcp_m
        Tool centre point in the flange frame, m.
    tool_radius_m
        Radius of the tool's collision capsule (flange to TCP), m.
    link_radius_scale
        Multiplier on the default collision radii (1.0: sized for a 200 kg class arm).
    iron_loss_at_top_speed_w
        Per-joint motor iron loss at top speed, W (see :class:`JointSpec`).
    inverter_loss_v
        Inverter conduction and switching loss per ampere of motor current, W/A (an
        equivalent voltage drop; the loss of axis i is ``inverter_loss_v * |I_i|``).
    supply_efficiency
        Efficiency of the power supply (rectifier, DC link) on the power the drives draw.
    brake_power_w, brake_min_idle_s
        Power (W) and minimal wait (s) of the idle mode ``brakes``; power 0: no such mode.
    bus_off_power_w, bus_off_min_idle_s
        The same for the idle mode ``bus-off``.
    payload_gyration_radius_m
        Radius of gyration of the payload about its centre of mass (at the TCP), m: its
        inertia is ``m k^2`` about every axis (0: a point mass).
    """

    name: str
    payload_kg: float
    nominal_reach_m: float
    base_height_m: float
    shoulder_offset_m: float
    upper_arm_m: float
    elbow_offset_m: float
    forearm_m: float
    wrist_m: float
    total_mass_kg: float
    position_limits_deg: tuple[
        tuple[float, float],
        tuple[float, float],
        tuple[float, float],
        tuple[float, float],
        tuple[float, float],
        tuple[float, float],
    ]
    max_speed_deg_s: Six
    max_acceleration_deg_s2: Six
    max_jerk_deg_s3: Six
    gear_ratio: Six
    torque_constant_nm_per_a: Six
    winding_resistance_ohm: Six
    rotor_inertia_kg_m2: Six
    viscous_friction_nm_s_per_rad: Six
    coulomb_friction_nm: Six
    standby_power_w: float
    regeneration_efficiency: float = 0.0
    counterbalance_fraction: float = 0.0
    link_mass_fractions: tuple[float, float, float, float, float, float, float] = (
        0.20,
        0.33,
        0.22,
        0.17,
        0.045,
        0.023,
        0.012,
    )
    tool_tcp_m: Vector3 = (0.25, 0.0, 0.0)
    tool_radius_m: float = 0.12
    link_radius_scale: float = 1.0
    iron_loss_at_top_speed_w: Six = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    inverter_loss_v: float = 0.0
    supply_efficiency: float = 1.0
    brake_power_w: float = 0.0
    brake_min_idle_s: float = 2.0
    bus_off_power_w: float = 0.0
    bus_off_min_idle_s: float = 25.0
    payload_gyration_radius_m: float = 0.0


@dataclass(frozen=True)
class RobotModel:
    """A complete 6-axis robot model (immutable).

    Attributes
    ----------
    name
        Robot id.
    payload_kg
        Rated payload, kg (information).
    nominal_reach_m
        Data-sheet reach, m (information).
    joints
        The six joints A1..A6 with their drives.
    links
        The six moving links (link i is moved by joint i).
    base_capsules
        Collision capsules of the fixed base, in the robot frame.
    base_mass_kg
        Mass of the fixed base (not part of the dynamics).
    tool_tcp_m
        Tool centre point in the flange (link 6) frame, m.
    tool_capsules
        Collision capsules of the tool, in the flange frame.
    standby_power_w, regeneration_efficiency, inverter_loss_v, supply_efficiency
        See :class:`KukaLikeSpec`.
    idle_modes
        Power-saving modes while waiting (:class:`IdleModeSpec`).
    payload_gyration_radius_m
        See :class:`KukaLikeSpec`.
    counterbalance_a2_coefficients_nm
        (c, s): the A2 balancer carries ``c*cos(q2) + s*sin(q2)`` of the torque the A2
        drive would otherwise have to apply; a function of q2 alone, hence a conservative
        (spring-like) torque.
    spec
        The compact spec the model was built from, if any.
    rigid_body
        Kinematics and dynamics from another source (a URDF): then ``joints`` may be any
        number (their drives and limits; their origins and axes are information),
        ``links`` and the capsules are empty, and collisions use the source's geometry.
    """

    name: str
    payload_kg: float
    nominal_reach_m: float
    joints: tuple[JointSpec, ...]
    links: tuple[LinkSpec, ...]
    base_capsules: tuple[Capsule, ...]
    base_mass_kg: float
    tool_tcp_m: Vector3
    tool_capsules: tuple[Capsule, ...]
    standby_power_w: float
    regeneration_efficiency: float = 0.0
    inverter_loss_v: float = 0.0
    supply_efficiency: float = 1.0
    idle_modes: tuple[IdleModeSpec, ...] = ()
    payload_gyration_radius_m: float = 0.0
    counterbalance_a2_coefficients_nm: tuple[float, float] = (0.0, 0.0)
    spec: KukaLikeSpec | None = field(default=None, compare=False, repr=False)
    rigid_body: RigidBody | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        if self.rigid_body is not None:
            if len(self.joints) != self.rigid_body.n_joints or self.links:
                raise ValueError(
                    f"robot {self.name!r}: a model of {self.rigid_body.n_joints} joints needs "
                    f"as many joint drives and no links, got {len(self.joints)} and "
                    f"{len(self.links)}"
                )
            return
        if len(self.joints) != N_JOINTS or len(self.links) != N_JOINTS:
            raise ValueError(
                f"robot {self.name!r}: a model needs {N_JOINTS} joints and {N_JOINTS} links, "
                f"got {len(self.joints)} and {len(self.links)}"
            )

    @property
    def n_joints(self) -> int:
        """Actuated joints (six for the built-in arms)."""
        return len(self.joints)

    # -- convenience arrays (SI units, radians) -------------------------------------------
    @property
    def joint_origins_m(self) -> NDArray[np.float64]:
        """(n, 3) joint origins in their parent link frames."""
        return np.array([j.origin_m for j in self.joints], dtype=float)

    @property
    def joint_axes(self) -> NDArray[np.float64]:
        """(n, 3) unit joint axes."""
        axes = np.array([j.axis for j in self.joints], dtype=float)
        return axes / np.linalg.norm(axes, axis=1, keepdims=True)

    @property
    def lower_limits_rad(self) -> NDArray[np.float64]:
        """(n,) lower joint position limits, rad."""
        return np.radians([j.position_limits_deg[0] for j in self.joints])

    @property
    def upper_limits_rad(self) -> NDArray[np.float64]:
        """(n,) upper joint position limits, rad."""
        return np.radians([j.position_limits_deg[1] for j in self.joints])

    @property
    def max_speed_rad_s(self) -> NDArray[np.float64]:
        """(n,) joint speed limits at 100 %, rad/s."""
        return np.radians([j.max_speed_deg_s for j in self.joints])

    @property
    def max_acceleration_rad_s2(self) -> NDArray[np.float64]:
        """(n,) joint acceleration limits, rad/s^2."""
        return np.radians([j.max_acceleration_deg_s2 for j in self.joints])

    @property
    def max_jerk_rad_s3(self) -> NDArray[np.float64]:
        """(n,) joint jerk limits, rad/s^3."""
        return np.radians([j.max_jerk_deg_s3 for j in self.joints])

    @property
    def gear_ratios(self) -> NDArray[np.float64]:
        """(n,) gear ratios (motor speed / joint speed)."""
        return np.array([j.gear_ratio for j in self.joints], dtype=float)

    @property
    def reach_m(self) -> float:
        """Horizontal distance from A1 to the wrist centre with the arm stretched, m."""
        origins = self.joint_origins_m
        forearm = origins[3] + origins[4]  # A3 to the wrist centre
        return float(abs(origins[1][0]) + abs(origins[2][0]) + math.hypot(forearm[0], forearm[2]))

    def payload_inertia_kg_m2(self, payload_kg: float) -> NDArray[np.float64]:
        """(3, 3) inertia of a payload of ``payload_kg`` about its centre of mass, kg m^2."""
        return payload_kg * self.payload_gyration_radius_m**2 * np.eye(3)

    def idle_mode(self, name: str) -> IdleModeSpec | None:
        """The idle mode ``name`` (``brakes``, ``bus-off``), ``None`` if there is none."""
        for mode in self.idle_modes:
            if mode.name == name:
                return mode
        return None

    @property
    def moving_mass_kg(self) -> float:
        """Mass of the six moving links, kg."""
        return float(sum(link.mass_kg for link in self.links))
