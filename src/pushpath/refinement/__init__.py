"""Issue 22: refine the learned simulator with physics pushes where the learners go.

:func:`~.command.run_refinement` runs the loop (:mod:`.loop`: learn on the simulator, push
in physics where the learners end and around the simulator's optimum, refit, relearn), the
blind comparison at the same push counts (:mod:`.blind`), the measurements (:mod:`.measure`)
and the figures (:mod:`.figure`); settings in ``conf/refinement.yaml`` (:mod:`.settings`).
"""
