"""Does the push path matter in physics, and can RL find a better one? (``pushpath paths``)

The study's simulator cannot see paths (its state is the cumulative push); the pybullet
scene can. This package asks the question there:

- :mod:`.task`: :class:`PhysicsPushTask`, the learners' batched-task protocol in pybullet
  (one scene per episode of a batch), so REINFORCE, eNAC and CMA-ES learn in physics with
  their own code and config;
- :mod:`.learning`: one learner trained in physics and on the simulator, both final paths
  read both ways;
- :mod:`.search`: a CMA-ES search in physics for a path better than the best straight push;
- :mod:`.dependence`: random paths against the straight push to their end point, and each
  simulator's error on them;
- :mod:`.timestep`: the scene's time-step convergence;
- :mod:`.summary`: the per-learner and per-arm numbers; :mod:`.settings`:
  ``conf/pathstudy.yaml``; :mod:`.command`: the jobs, their cache and the record
  (``results/paths/``), which notebook 08 shows.
"""

from .task import PhysicsPushTask

__all__ = ["PhysicsPushTask"]
