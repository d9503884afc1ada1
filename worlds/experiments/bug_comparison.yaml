# The book's comparison of the bug algorithms (McGough §4.3 "The Bug algorithms", §4.4 "Bug
# simulations"): Bug 1, Bug 2, Bug 3 and Tangent Bug on
#   - the comb family comb_1 ... comb_8: Bug 1's path stays about constant while Bug 2's grows
#     with the number of teeth n (Bug 1 wins beyond n ≈ 3); `teeth` is read from the file name,
#     so the report plots path length versus n;
#   - bug2_fails (Fig. 4.20): Bug 2 as the §4.3.2 prose states it (leave_rule: any) cycles,
#     Bug 1 and Bug 3 arrive, and so does Bug 2 with Lumelsky's rule (the default, "closer");
#   - the open fields open_01 ... open_20 (seeded convex obstacles): every algorithm arrives;
#     tangent bug's paths are the shortest on average, Bug 1's the longest.
# The worlds' robot has a bump ring and a pose sensor; tangent bug needs a range sensor, so it
# drives the same robot with a 360-beam lidar of range 5 m (robots/nav_lidar.yaml).
# The sensors have no noise, so every seed gives the same run: the report marks those rows
# "identical" and gives them no interval. A randomize: section (starts, goals, obstacle jitter
# or sensor noise drawn per seed) makes seeds matter; it is left out here because it would
# move the combs whose §4.4 result this comparison reproduces.
# Run:     arena batch worlds/experiments/bug_comparison.yaml --out out/bug_comparison
#          (435 runs; about 2 minutes on 2 cores; the batch writes its report when it finishes)
# Publish: arena report out/bug_comparison --to docs/bug_comparison   (report.md, plots, summary.csv)
name: bug-comparison
description: >
  McGough §4.3-4.4: Bug 1, Bug 2 (Lumelsky's leave rule, and the "leave wherever the m-line is
  met" rule of the book's prose), Bug 3 and Tangent Bug on the comb family, the world where
  Bug 2 fails and 20 open fields. Each controller drives the scenario's first robot.
scenarios:
  - {file: "../nav/comb_*.yaml", params_from_name: 'comb_(?P<teeth>\d+)', group: combs}
  - {file: ../nav/bug2_fails.yaml, group: bug2_fails}
  - {file: "../nav/open_*.yaml", group: open fields}
controllers:
  bug1: {class: "controllers.bug1:Bug1"}
  bug2: {class: "controllers.bug2:Bug2"}
  bug2_any: {class: "controllers.bug2:Bug2", params: {leave_rule: any}}
  bug3: {class: "controllers.bug3:Bug3"}
  tangent_bug: {class: "controllers.tangent_bug:TangentBug", model: ../../robots/nav_lidar.yaml}
seeds: 1-3
metrics: [status, time_to_goal, path_length, collisions, reason, events.hit_point, events.leave_point]
time_limit: 900        # [s] wall clock per run; a run past it is killed and recorded
trajectories: first_seed
