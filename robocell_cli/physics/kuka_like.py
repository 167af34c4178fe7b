"""The KUKA-like builder: a compact :class:`~robocell_cli.physics.model.KukaLikeSpec` to an
explicit :class:`~robocell_cli.physics.model.RobotModel` (link inertials from the geometry,
the A2 balancer fitted to the gravity torque), and the spec's validation.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import fields, replace

import numpy as np

from robocell_cli.physics.dynamics import gravity_torques
from robocell_cli.physics.model import (
    BRAKES,
    BUS_OFF,
    N_JOINTS,
    Capsule,
    IdleModeSpec,
    Inertia6,
    JointSpec,
    KukaLikeSpec,
    LinkSpec,
    RobotModel,
    Six,
    Vector3,
)
from robocell_cli.physics.robot_parameters import parse_parameters

_JOINT_AXES: tuple[Vector3, ...] = (
    (0.0, 0.0, -1.0),
    (0.0, 1.0, 0.0),
    (0.0, 1.0, 0.0),
    (-1.0, 0.0, 0.0),
    (0.0, 1.0, 0.0),
    (-1.0, 0.0, 0.0),
)
_JOINT_NAMES = tuple(f"A{k}" for k in range(1, N_JOINTS + 1))


def _rod_inertia(mass: float, length: float, radius: float) -> Inertia6:
    """Inertia of a solid cylinder along x about its centre: (ixx, iyy, izz, 0, 0, 0)."""
    axial = 0.5 * mass * radius**2
    transverse = mass * (3.0 * radius**2 + length**2) / 12.0
    return (axial, transverse, transverse, 0.0, 0.0, 0.0)


def _vertical_cylinder_inertia(mass: float, height: float, radius: float) -> Inertia6:
    """Inertia of a solid cylinder along z about its centre."""
    axial = 0.5 * mass * radius**2
    transverse = mass * (3.0 * radius**2 + height**2) / 12.0
    return (transverse, transverse, axial, 0.0, 0.0, 0.0)


def _six(values: Sequence[float]) -> Six:
    return (
        float(values[0]),
        float(values[1]),
        float(values[2]),
        float(values[3]),
        float(values[4]),
        float(values[5]),
    )


def build_kuka_like_robot(spec: KukaLikeSpec) -> RobotModel:
    """Build the explicit :class:`RobotModel` of a KUKA-like arm.

    Link inertials are modelled as solid cylinders sized from the geometry; the shares of
    the total mass come from ``spec.link_mass_fractions``.  See ``docs/physics.md``.

    Parameters
    ----------
    spec
        The compact description (validated by :func:`validate_spec`).

    Returns
    -------
    RobotModel
        The model, with ``spec`` attached.

    Raises
    ------
    ValueError
        If the spec is inconsistent (see :func:`validate_spec`).
    """
    validate_spec(spec)
    s = spec.link_radius_scale
    h, a1, a2 = spec.base_height_m, spec.shoulder_offset_m, spec.upper_arm_m
    e, a3, w = spec.elbow_offset_m, spec.forearm_m, spec.wrist_m
    masses = [spec.total_mass_kg * f for f in spec.link_mass_fractions]
    base_mass, m1, m2, m3, m4, m5, m6 = masses

    origins: tuple[Vector3, ...] = (
        (0.0, 0.0, 0.0),
        (a1, 0.0, h),
        (a2, 0.0, 0.0),
        (0.0, 0.0, e),
        (a3, 0.0, 0.0),
        (w, 0.0, 0.0),
    )
    joints = tuple(
        JointSpec(
            name=_JOINT_NAMES[i],
            origin_m=origins[i],
            axis=_JOINT_AXES[i],
            position_limits_deg=(
                float(spec.position_limits_deg[i][0]),
                float(spec.position_limits_deg[i][1]),
            ),
            max_speed_deg_s=spec.max_speed_deg_s[i],
            max_acceleration_deg_s2=spec.max_acceleration_deg_s2[i],
            max_jerk_deg_s3=spec.max_jerk_deg_s3[i],
            gear_ratio=spec.gear_ratio[i],
            torque_constant_nm_per_a=spec.torque_constant_nm_per_a[i],
            winding_resistance_ohm=spec.winding_resistance_ohm[i],
            rotor_inertia_kg_m2=spec.rotor_inertia_kg_m2[i],
            viscous_friction_nm_s_per_rad=spec.viscous_friction_nm_s_per_rad[i],
            coulomb_friction_nm=spec.coulomb_friction_nm[i],
            iron_loss_at_top_speed_w=spec.iron_loss_at_top_speed_w[i],
        )
        for i in range(N_JOINTS)
    )

    # link 1 (rotating column): from the floor turntable up to the A2 axis, slightly ahead
    r1 = 0.35 * s
    link1 = LinkSpec(
        name="link1",
        mass_kg=m1,
        com_m=(0.4 * a1, 0.0, 0.6 * h),
        inertia_kg_m2=_vertical_cylinder_inertia(m1, 0.6 * h, r1),
        capsules=(Capsule((0.0, 0.0, 0.35 * h), (a1, 0.0, h), r1),),
    )
    # link 2 (upper arm): from A2 to A3
    r2 = 0.22 * s
    link2 = LinkSpec(
        name="link2",
        mass_kg=m2,
        com_m=(0.45 * a2, 0.0, 0.0),
        inertia_kg_m2=_rod_inertia(m2, a2, r2),
        capsules=(Capsule((0.0, 0.0, 0.0), (a2, 0.0, 0.0), r2),),
    )
    # link 3 (elbow housing with the wrist motors behind A3)
    r3 = 0.22 * s
    elbow_len = 0.55 * s
    link3 = LinkSpec(
        name="link3",
        mass_kg=m3,
        com_m=(0.1 * a3, 0.0, e),
        inertia_kg_m2=_rod_inertia(m3, elbow_len + 0.2 * a3, r3),
        capsules=(Capsule((-0.35 * s, 0.0, e), (0.25 * a3, 0.0, e), r3),),
    )
    # link 4 (forearm tube): from A4 (on the forearm axis at A3) to the wrist centre
    r4 = 0.15 * s
    link4 = LinkSpec(
        name="link4",
        mass_kg=m4,
        com_m=(0.5 * a3, 0.0, 0.0),
        inertia_kg_m2=_rod_inertia(m4, 0.75 * a3, r4),
        capsules=(Capsule((0.25 * a3, 0.0, 0.0), (a3, 0.0, 0.0), r4),),
    )
    # link 5 (wrist): from the wrist centre to the A6 bearing
    r5 = 0.12 * s
    link5 = LinkSpec(
        name="link5",
        mass_kg=m5,
        com_m=(0.4 * w, 0.0, 0.0),
        inertia_kg_m2=_rod_inertia(m5, max(w, 0.1), r5),
        capsules=(Capsule((0.0, 0.0, 0.0), (w, 0.0, 0.0), r5),),
    )
    # link 6 (flange): a disc at the flange; the tool has its own capsule
    r6 = 0.09 * s
    link6 = LinkSpec(
        name="link6",
        mass_kg=m6,
        com_m=(-0.03, 0.0, 0.0),
        inertia_kg_m2=_rod_inertia(m6, 0.06, r6),
        capsules=(),
    )
    tcp = spec.tool_tcp_m
    tool_capsules: tuple[Capsule, ...] = ()
    if math.hypot(*tcp) > 0.0 and spec.tool_radius_m > 0.0:
        tool_capsules = (Capsule((0.0, 0.0, 0.0), tcp, spec.tool_radius_m),)
    base_radius = 0.45 * s
    base_capsules = (Capsule((0.0, 0.0, 0.0), (0.0, 0.0, 0.3 * h), base_radius),)

    links = (link1, link2, link3, link4, link5, link6)
    model = RobotModel(
        name=spec.name,
        payload_kg=spec.payload_kg,
        nominal_reach_m=spec.nominal_reach_m,
        joints=joints,
        links=links,
        base_capsules=base_capsules,
        base_mass_kg=base_mass,
        tool_tcp_m=tcp,
        tool_capsules=tool_capsules,
        standby_power_w=spec.standby_power_w,
        regeneration_efficiency=spec.regeneration_efficiency,
        inverter_loss_v=spec.inverter_loss_v,
        supply_efficiency=spec.supply_efficiency,
        idle_modes=tuple(
            IdleModeSpec(name, power, min_idle)
            for name, power, min_idle in (
                (BRAKES, spec.brake_power_w, spec.brake_min_idle_s),
                (BUS_OFF, spec.bus_off_power_w, spec.bus_off_min_idle_s),
            )
            if power > 0.0
        ),
        payload_gyration_radius_m=spec.payload_gyration_radius_m,
        spec=spec,
    )
    if spec.counterbalance_fraction > 0.0:
        model = replace(
            model,
            counterbalance_a2_coefficients_nm=_counterbalance_coefficients(
                model, spec.counterbalance_fraction
            ),
        )
    return model


#: Reference pose of A3..A6 (deg) at which the A2 balancer is sized.
BALANCER_REFERENCE_POSE_DEG: Six = (0.0, -90.0, 90.0, 0.0, 0.0, 0.0)


def _counterbalance_coefficients(model: RobotModel, fraction: float) -> tuple[float, float]:
    """Fit ``c*cos(q2) + s*sin(q2)`` to ``fraction`` x the unloaded A2 gravity torque.

    The gravity torque on A2 at fixed q3..q6 is exactly of that form in q2, so two samples
    determine it.
    """
    ref = np.radians(np.array(BALANCER_REFERENCE_POSE_DEG))
    at_zero = ref.copy()
    at_zero[1] = 0.0
    at_quarter = ref.copy()
    at_quarter[1] = math.pi / 2
    unbalanced = replace(model, counterbalance_a2_coefficients_nm=(0.0, 0.0))
    tau = gravity_torques(unbalanced, np.stack([at_zero, at_quarter]), payload_kg=0.0)
    return (fraction * float(tau[0, 1]), fraction * float(tau[1, 1]))


# ---------------------------------------------------------------------------------------
# validation
# ---------------------------------------------------------------------------------------


def validate_spec(spec: KukaLikeSpec) -> None:
    """Check a compact spec against the rules of its fields (one place for them:
    :class:`~robocell_cli.physics.robot_parameters.RobotParameters`).

    Raises
    ------
    ValueError
        One line naming every bad field: a non-positive length, mass, limit or drive
        value, lower >= upper limit, mass fractions not summing to 1, a share outside
        [0, 1], a wrongly sized tuple.
    """
    parse_parameters(
        {f.name: getattr(spec, f.name) for f in fields(KukaLikeSpec)}, f"robot {spec.name!r}"
    )
