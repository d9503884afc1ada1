# McGough §22.4 (the figure-8 demo) and §3.12.2 (IK): the 8 x = a sin(2πt/P),
# y = b sin(4πt/P) about a given centre, turned by 30 degrees, driven by the wheel speeds
# of eq. 3.5 with a small position feedback (gain 1/s) from the pose sensor. The robot
# starts at the centre heading along the curve, atan2(2b, a) + 30 = 73.66 degrees.
# Expected: status done after one loop (30 s), back at the centre within a few cm.
name: paths-figure8
seed: 1
max_time: 35
world: {size: [8, 6]}
robots:
  - name: dd
    model: ../../robots/nav_bump.yaml
    pose: [4, 3, 73.659808]
    controller:
      class: controllers.basic_motion:Figure8
      params: {a: 2.5, b: 1.0, period: 30, loops: 1, center: [4, 3], rotation_deg: 30, gain: 1.0}
