"""Notebook 07: how far the study's conclusions carry (issue 12).

The canonical pipeline learned on one object with one simulator. Here the density grid, the
RBFN simulator and the tuned comparison's reading (``robustness.reading_arms``) are rerun on
scene *variants* (:mod:`.variants`: pusher stiffness, support model, object, a finer grid),
each variant a job in a worker process (:mod:`.jobs`); the learned paths of each object are
executed on every object (:mod:`.transfer`), and the simulators are scored on fresh off-grid physics
pushes (:mod:`.offgrid`). :mod:`.summaries` reads each variant's grid: travel, validity,
rotation range, the straight push's forces.
"""
