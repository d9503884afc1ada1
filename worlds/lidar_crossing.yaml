# Four tangent-bug robots with 360-beam lidars (McGough §4.3.4) cross a room to the opposite
# corners past each other and three obstacles: the live view's and the gallery's picture of
# several robots' beams, each in its robot's colour.
#   arena view worlds/lidar_crossing.yaml
#   arena run worlds/lidar_crossing.yaml --plot crossing.png --video crossing.gif --fps 5
name: lidar-crossing
seed: 1
dt: 0.02
max_time: 60
world:
  size: [12, 8]
  obstacles:
    - {type: rect, center: [6, 4], size: [1.2, 1.2]}
    - {type: circle, center: [3.5, 5.5], radius: 0.5}
    - {type: polygon, points: [[8.2, 1.6], [9.4, 2.0], [8.6, 3.0]]}
robots:
  - {name: r1, model: ../robots/nav_lidar.yaml, pose: [1, 1, 34], goal: [11, 7],
     controller: {class: "controllers.tangent_bug:TangentBug"}}
  - {name: r2, model: ../robots/nav_lidar.yaml, pose: [11, 7, -146], goal: [1, 1],
     controller: {class: "controllers.tangent_bug:TangentBug"}}
  - {name: r3, model: ../robots/nav_lidar.yaml, pose: [1, 7, -34], goal: [11, 1],
     controller: {class: "controllers.tangent_bug:TangentBug"}}
  - {name: r4, model: ../robots/nav_lidar.yaml, pose: [11, 1, 146], goal: [1, 7],
     controller: {class: "controllers.tangent_bug:TangentBug"}}
