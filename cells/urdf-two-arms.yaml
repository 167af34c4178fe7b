# Two arms given as URDF files hand a part over on a fixture (docs/cell-format.md, URDF robots).
#
# The robots are KR 210 R2700-class arms described by a URDF with collision meshes:
# cells/urdf/robocell_kr210/urdf/kr210-r2700.urdf and its STL boxes in meshes/, which robocell
# wrote itself from its built-in kr210-r2700 preset (robocell_cli.physics.urdf.export.write_urdf),
# so the URDF's kinematics and inertials are the preset's and a reader can check them.
# Pinocchio reads the URDF (kinematics, inertials, gravity); the drives (gear ratios, motor
# constants, friction, standby and idle-mode powers) are the preset's; coal checks the collision
# meshes' convex hulls against each other and against the obstacles.
# It needs the optional extra: pip install 'robocell[urdf]'.
#
# Layout (cell frame, m; z up): `loader` stands at (0, 0) facing +x, `unloader` at (3.0, 0)
# facing -x.  The fixture (a 0.6 x 0.8 x 0.7 m box, top at z = 0.7) stands between them at
# x = 1.5; each robot has a conveyor (0.6 x 0.5 x 0.7 m boxes) on its +y side.
# `loader` picks a part from its conveyor and places it on the fixture; `unloader` may fetch it
# only after it was placed (the link), and puts it on its own conveyor.  Both reach over the
# fixture: started together their wrists meet there, and the simulate-optimise-resolve loop
# turns each contact the simulator finds into a cut.  A pose that touched the fixture or a
# conveyor would be a path fault (no schedule avoids it), never a cut.
#
# Joint values in degrees (A1..A6, the controller's); the URDF's angles are the same here
# (controller_angles would map sign and offset per joint otherwise).  The tool points down.
name: urdf-two-arms
description: Two URDF arms (KR 210 R2700 class) hand a part over on a fixture between two
  conveyors; the meshes' hulls are checked for collisions with each other and the obstacles.
safety_gap: 0.1
profile_degrees: [-3, -2, -1, 0, 1]
obstacles:
- {name: fixture, box: [0.6, 0.8, 0.7], pose: {x: 1.5, y: 0.0, z: 0.35}}
- {name: in-conveyor, box: [0.6, 0.5, 0.7], pose: {x: 0.0, y: 1.6, z: 0.35}}
- {name: out-conveyor, box: [0.6, 0.5, 0.7], pose: {x: 3.0, y: 1.6, z: 0.35}}
robots:
- name: loader
  model:
    urdf:
      file: urdf/robocell_kr210/urdf/kr210-r2700.urdf
      packages: {robocell_kr210: urdf/robocell_kr210}
      tcp: {frame: tool0}
    drives: {preset: kr210-r2700}
    payload: 20.0
  base: {x: 0.0, y: 0.0, yaw: 0.0}
  idle_modes:  # the kr210-r2700 drives' brakes and bus-off modes (docs/physics.md)
  - {name: brakes, min_idle: 2.0, power: 247.0}
  - {name: bus-off, min_idle: 25.0, power: 172.0}
  home: [-45.0, -100.0, 110.0, 0.0, 80.0, 0.0]
  vertices:
  - name: L-pick
    operations:
    - {name: L-above-conveyor, joints: [-90.0, -87.6, 88.5, 0.0, 89.1, 0.0], zone: coarse}
    - {name: L-grip, joints: [-90.0, -83.3, 103.5, 0.0, 69.8, 0.0], zone: fine}
    post_wait: 0.5
  - name: L-place
    operations:
    - {name: L-lift, joints: [-90.0, -87.6, 88.5, 0.0, 89.1, 0.0], zone: fine}
    - {name: L-above-fixture, joints: [0.0, -92.5, 91.0, 0.0, 91.5, 0.0], zone: coarse}
    - {name: L-release, joints: [0.0, -89.9, 105.5, 0.0, 74.4, 0.0], zone: fine}
    post_wait: 0.5
  - name: L-home
    operations:
    - {name: L-retreat, joints: [0.0, -92.5, 91.0, 0.0, 91.5, 0.0], zone: fine}
    - {name: L-home, joints: [-45.0, -100.0, 110.0, 0.0, 80.0, 0.0], zone: fine}
    prior_wait: true
- name: unloader
  model:
    urdf:
      file: urdf/robocell_kr210/urdf/kr210-r2700.urdf
      packages: {robocell_kr210: urdf/robocell_kr210}
      tcp: {frame: tool0}
    drives: {preset: kr210-r2700}
    payload: 20.0
  base: {x: 3.0, y: 0.0, yaw: 180.0}
  idle_modes:
  - {name: brakes, min_idle: 2.0, power: 247.0}
  - {name: bus-off, min_idle: 25.0, power: 172.0}
  home: [45.0, -100.0, 110.0, 0.0, 80.0, 0.0]
  vertices:
  - name: U-pick
    operations:
    - {name: U-above-fixture, joints: [0.0, -92.5, 91.0, 0.0, 91.5, 0.0], zone: coarse}
    - {name: U-grip, joints: [0.0, -89.9, 105.5, 0.0, 74.4, 0.0], zone: fine}
    post_wait: 0.5
    prior_wait: true
  - name: U-place
    operations:
    - {name: U-lift, joints: [0.0, -92.5, 91.0, 0.0, 91.5, 0.0], zone: fine}
    - {name: U-above-conveyor, joints: [90.0, -87.6, 88.5, 0.0, 89.1, 0.0], zone: coarse}
    - {name: U-release, joints: [90.0, -83.3, 103.5, 0.0, 69.8, 0.0], zone: fine}
    post_wait: 0.5
  - name: U-home
    operations:
    - {name: U-retreat, joints: [90.0, -87.6, 88.5, 0.0, 89.1, 0.0], zone: fine}
    - {name: U-home, joints: [45.0, -100.0, 110.0, 0.0, 80.0, 0.0], zone: fine}
links:
# the hand-over: the unloader may start towards the fixture once the part is released
- {from: L-place, to: U-pick, type: finish_to_start}
