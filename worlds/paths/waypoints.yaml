# McGough exercise 10.2 #4 (§10.1.4 P control through points, §10.1.8 speed ramps): drive
# the differential robot along (0,0), (1,1), (2,0), (3,-1) at uniform speed with a P
# controller; ramp up at the first point, ramp down to a stop at the last. The world's
# rectangle starts at (0, 0), so the book's points are shifted by (1, 2). Expected: status
# done, the robot within `tolerance` (5 cm) of the last point (4, 1), about 4.1 m driven.
name: paths-waypoints
seed: 1
max_time: 40
world: {size: [5.5, 4]}
robots:
  - name: dd
    model: ../../robots/nav_bump.yaml
    pose: [1, 2, 0]
    controller:
      class: controllers.waypoints:Waypoints
      params:
        points: [[1, 2], [2, 3], [3, 2], [4, 1]]
        speed: 0.3          # [m/s] uniform cruise speed
        kp: 2.0             # P control on the heading error (ki = kd = 0)
        accel: 0.5          # [m/s^2] ramp up from the first point, down to the last
        tolerance: 0.05     # [m] done this close to the last point
