"""The simulation: a fixed-step loop over controllers, drives, physics, sensors and rules.

The package holds one concept per module: :mod:`.simulation` (the scenario built and its
step loop), :mod:`.substeps` (how many physics sub-steps a step needs), :mod:`.control`
(controllers: attached, called, their commands and faults), :mod:`.hooks` (how services
observe a run: callbacks, events, finishing a robot), :mod:`.results` (trajectories, the
sensor log and the run's result), :mod:`.bodies` (every robot's pose read and control
velocity written at once, for many robots) and :mod:`.api` (:func:`load` and :func:`load_text`).

>>> import arena
>>> sim = arena.load_text('''
... max_time: 1.0
... world: {size: [4, 4]}
... robots:
...   - name: r1
...     pose: [1, 2, 0]
...     model: {shape: {type: circle, radius: 0.15},
...             drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}
...     controller: {class: "controllers.basic_motion:Constant", params: {v: 0.5}}
... ''')
>>> result = sim.run()
>>> round(result.robots["r1"].final_pose[0], 1)
1.5
"""

from .api import load, load_text
from .hooks import MAX_EVENTS
from .simulation import Simulation
from .substeps import MAX_SUBSTEPS, MIN_REACH

__all__ = ["Simulation", "load", "load_text", "MAX_EVENTS", "MAX_SUBSTEPS", "MIN_REACH"]
