# McGough exercise 10.2 #7 (§3.12.2 IK from a path, §5.4.3 Mecanum IK eq. 5.6): drive along
# x(t) = 2t - 1, y(t) = 3t + 4 with unit speed, here from t = 1, p = (1, 7), to t = 2.5,
# p = (4, 11.5), which lies inside the world's rectangle unshifted. The differential robot
# faces along the line (heading atan2(3, 2)) and gets the wheel speeds of eq. 3.5; the
# Mecanum robot follows the same line shifted 1.5 m to the right, keeping heading 0 (it
# slides along the line by eq. 5.6), at half the speed. Open loop. Expected: both done,
# within 3 cm of the line throughout and of its end point.
name: paths-line-ik
seed: 1
max_time: 30
world: {size: [7, 13]}
robots:
  - name: dd
    model: ../../robots/nav_bump.yaml
    pose: [1, 7, 56.30993247402]
    controller:
      class: controllers.path_ik:PathIK
      params: {x: "2*t - 1", y: "3*t + 4", t_start: 1, t_end: 2.5, speed: 1.0}
  - name: mec
    model: ../../robots/nav_mecanum.yaml
    pose: [2.5, 7, 0]
    controller:
      class: controllers.path_ik:PathIK
      params: {x: "2*t - 1", y: "3*t + 4", t_start: 1, t_end: 2.5, speed: 0.5, origin: [1.5, 0],
               heading: fixed}
