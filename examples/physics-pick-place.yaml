name: physics-pick-place
cycle_time: 30.0
safety_gap: 0.1
robots:
- name: loader
  model: {preset: kr210-r2700, payload: 80.0}
  base: {x: 0.0, y: 0.0, yaw: 0.0}
  home: [0.0, -90.0, 90.0, 0.0, 0.0, 0.0]
  vertices:
  - name: L-pick
    operations:
    - {name: L-above-pick, joints: [-60.0, -70.0, 80.0, 0.0, 30.0, 0.0], zone: coarse}
    - {name: L-pick, joints: [-60.0, -50.0, 95.0, 0.0, 45.0, 0.0]}
    movement: {min: 1.0, max: 30.0}
  - name: L-place
    operations:
    - {name: L-above-place, joints: [30.0, -75.0, 85.0, 10.0, 25.0, 20.0], zone: coarse}
    - {name: L-place, joints: [45.0, -55.0, 100.0, 10.0, 40.0, 30.0]}
    movement: {min: 1.0, max: 30.0}
    post_wait: 0.5
  - name: L-home
    operations:
    - {name: L-home, joints: [0.0, -90.0, 90.0, 0.0, 0.0, 0.0]}
    movement: {min: 1.0, max: 30.0}
- name: welder
  model: {preset: kr300-r2500, payload: 40.0}
  base: {x: 4.5, y: 0.0, yaw: 180.0}
  home: [0.0, -90.0, 90.0, 0.0, 0.0, 0.0]
  vertices:
  - name: W-approach
    operations:
    - {name: W-above, joints: [-20.0, -80.0, 70.0, 0.0, 60.0, 0.0], zone: coarse}
    - {name: W-seam-start, joints: [-25.0, -60.0, 85.0, 5.0, 55.0, -10.0]}
    movement: {min: 1.0, max: 30.0}
  - name: W-seam
    operations:
    - {name: W-seam-mid, joints: [-5.0, -58.0, 88.0, 5.0, 50.0, -10.0], zone: coarse}
    - {name: W-seam-end, joints: [15.0, -60.0, 85.0, 5.0, 55.0, -10.0]}
    movement: {min: 1.0, max: 30.0}
    post_wait: 1.0
  - name: W-retract
    operations:
    - {name: W-retract, joints: [0.0, -90.0, 90.0, 0.0, 0.0, 0.0]}
    movement: {min: 1.0, max: 30.0}
links:
- {from: L-place, to: W-approach, offset: 0.5}
