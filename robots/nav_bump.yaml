# Navigation robot for the tactile bug family (McGough §4.3): a differential drive of
# radius 0.18 m with an 8-switch bump ring all round and a ground-truth pose sensor.
name: nav-bump
shape: {type: circle, radius: 0.18}
mass: 4.0
friction: 0.7                # a rubber bumper (the default): the navigation controllers never push into what they touch
drive:
  type: differential
  wheel_radius: 0.05
  axle_half_length: 0.15
  max_wheel_speed: 20          # [rad/s] -> 1 m/s
sensors:
  - {name: bump, type: bump_ring, count: 8, start_deg: 0, end_deg: 315}
  - {name: pose, type: pose}
