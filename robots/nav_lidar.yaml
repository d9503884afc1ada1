# Navigation robot for tangent bug and potential fields (McGough §4.3.4, §17.1): the
# bump robot plus a 360-beam lidar of range 5 m (the book's finite range R), 10 Hz.
name: nav-lidar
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
  - {name: lidar, type: lidar, beams: 360, fov_deg: 360, range: [0.05, 5]}
  - {name: pose, type: pose}
