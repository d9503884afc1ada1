# McGough §10.1.4 ("place the goal points into an array ..."): a Sequence of GotoPID
# controllers, one per point; each finishes with Done("done") at its point and the next
# one starts, at its own 20 Hz rate (so its derivative term uses its own 0.05 s). The last
# point is the scenario's goal. Expected: status reached_goal, a sequence_step event per point.
name: paths-goto-sequence
seed: 1
max_time: 60
world: {size: [6, 5]}
robots:
  - name: dd
    model: ../../robots/nav_bump.yaml
    pose: [1, 1, 0]
    goal: [1, 4]
    controller:
      class: controllers.sequence:Sequence
      params:
        steps:
          - {class: controllers.goto_pid:GotoPID, params: {goal: [4, 1]}}
          - {class: controllers.goto_pid:GotoPID, params: {goal: [5, 3]}}
          - {class: controllers.goto_pid:GotoPID, params: {goal: [3, 4.2], kd: 0.2}}
          - {class: controllers.goto_pid:GotoPID}
