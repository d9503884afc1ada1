# McGough §4.7 (cubic-spline guidance): a spline through waypoints, tracked by IK, with
# no scenario goal: the last waypoint is the end. Expected: status done within
# `tolerance` (5 cm) of (6, 4).
name: paths-spline
seed: 1
max_time: 60
world: {size: [7, 5]}
robots:
  - name: dd
    model: ../../robots/nav_bump.yaml
    pose: [1, 1, 0]
    controller:
      class: controllers.spline_follow:SplineFollow
      params: {waypoints: [[3, 3], [5, 2], [6, 4]], tolerance: 0.05}
