"""Closing the loop: learned push paths executed in the physics scene, against straight pushes.

This package executes (:mod:`.paths`) and searches (:mod:`.search`) in pybullet; the numbers
read from the tables it makes are :mod:`pushpath.metrics.transfer`, which imports nothing here.

The study's frame is experiments -> data -> simulator -> RL -> back to the
manipulation system. For each learner, the noise-free push path of its policy
mean on the RBFN simulator (:func:`pushpath.agents.mean_path`) is H directions
``(theta, alpha)``; each is clipped to the task's action box (as the simulator
does), converted to deg and followed for ``P_max / H`` mm in the pybullet
scene (:meth:`pushpath.scene.PushScene.push_path`). Compared per learner:

- ``achieved``: the scene's ``V_r`` after the path and ``r_stepV = V_r . V_r'``;
- ``predicted``: the RBFN's ``V_r`` and ``r_stepV`` at the simulator's final state;
- ``straight``: the best straight push of the density grid, the largest
  ``r_stepV`` over valid grid pushes at the longest length (mean over repeats),
  from the data set (:func:`pushpath.metrics.transfer.best_straight_push`);
- ``end_straight``: one straight push at ``P_max`` along the path's end direction
  (the simulator's final ``theta, alpha``), executed in the scene;
- ``same_end``: one straight push to the path's executed end point (its cumulative
  push: same direction *and* length), executed in the scene;
- ``continuous``: the best straight push at ``P_max`` found in physics over continuous
  ``(theta, alpha)`` within the grid's bounds (:func:`best_continuous_straight_push`).

**Path independence of the study's simulator.** The RBFN task's state is the
cumulative push ``[theta, alpha, P_l]`` (:mod:`pushpath.surrogate.simulator`), and a
step only adds ``P_max / H`` along the action's direction to the cumulative
displacement: two action sequences with the same summed displacement reach the same
``x_H`` and so the same ``r_stepV(x_H)`` (tested; only the clip to the measured range,
when active on the way, can make them differ). The task outcome the study optimises is
therefore a function of the path's end point alone; the path shape enters only the
intermediate step rewards. That is the study's design and its limitation: in the
simulator, a path can do no better than the best straight push to a point within
``P_max``. Whether the *physics* rewards path shape is what ``same_end`` (same end
point, straight) and ``end_straight`` (same direction, full ``P_max``) measure.

The simulator's final state is the cumulative displacement converted to push
parameters *and clipped to the measured range after every step*; the scene
executes the unclipped path. They agree unless the clip was active
(``sim_clipped``; only alpha can leave the box, when tilted segments add up).
Units: deg, mm; differences ``a_minus_b`` are ``a - b`` of r_stepV in deg.
"""

from .paths import cumulative_push, learned_directions, transfer_table
from .search import (
    Bounds,
    StraightPushSearch,
    best_continuous_straight_push,
    initial_simplex,
    search_for_task,
    search_straight_push,
    straight_push_outcome,
    sweep_nodes,
    task_bounds,
)

__all__ = [
    "Bounds",
    "StraightPushSearch",
    "best_continuous_straight_push",
    "cumulative_push",
    "initial_simplex",
    "learned_directions",
    "search_for_task",
    "search_straight_push",
    "straight_push_outcome",
    "sweep_nodes",
    "task_bounds",
    "transfer_table",
]
