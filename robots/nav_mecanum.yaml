# Navigation robot with a mecanum drive (McGough §5.4), the same 0.18 m disk, bump ring,
# lidar and pose sensor as robots/nav_lidar.yaml, for the drive-independence tests.
name: nav-mecanum
shape: {type: circle, radius: 0.18}
mass: 4.0
friction: 0.7                # a rubber bumper (the default): the navigation controllers never push into what they touch
drive: {type: mecanum, wheel_radius: 0.05, half_wheelbase: 0.1, half_track: 0.12, max_wheel_speed: 20}
sensors:
  - {name: bump, type: bump_ring, count: 8, start_deg: 0, end_deg: 315}
  - {name: lidar, type: lidar, beams: 360, fov_deg: 360, range: [0.05, 5]}
  - {name: pose, type: pose}
