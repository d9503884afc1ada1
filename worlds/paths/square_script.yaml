# A 1 m square by a timed script (McGough §22.4: "to drive a simple shape like a square,
# set the wheel speeds for the right times"): four times 2 s straight at 0.5 m/s, then a
# quarter turn of exactly pi/2 s at 1 rad/s, then 0.1 s at rest (the body trails its drive
# by about a step under the default max_accel; the rest lets it settle before the run
# ends). The script keeps each duration exactly (a turn of pi/2 s turns pi/2 rad, not
# 1.58 rad), and max_time is exactly the script's length. Expected: status done (not
# timeout), the robot back at its start within a millimetre and heading 360 degrees
# within a hundredth of a degree.
name: paths-square-script
seed: 1
max_time: 14.383185307179586      # 4 x (2 + pi/2) + 0.1 s
world: {size: [4, 4]}
robots:
  - name: dd
    model: ../../robots/nav_bump.yaml
    pose: [1.5, 1.5, 0]
    controller:
      class: controllers.drive_demos:Script
      params:
        steps:
          - {duration: 2, twist: {v: 0.5}}
          - {duration: 1.5707963267948966, twist: {omega: 1.0}}
          - {duration: 2, twist: {v: 0.5}}
          - {duration: 1.5707963267948966, twist: {omega: 1.0}}
          - {duration: 2, twist: {v: 0.5}}
          - {duration: 1.5707963267948966, twist: {omega: 1.0}}
          - {duration: 2, twist: {v: 0.5}}
          - {duration: 1.5707963267948966, twist: {omega: 1.0}}
          - {duration: 0.1, twist: {v: 0.0}}
