"""A fair comparison (issue 20): each learner at its own step size, the haptic weight as an axis.

For the visual reward the return's unit is a step size in disguise: REINFORCE's update
``alpha (R - b) e`` and eNAC's ``alpha g_n`` are linear in the return, so rewards times c
train exactly as alpha times c (``tests/agents/test_step_size_equivalence.py``). Only eNAC's
scale-free step (invariant to the return's scale) and the slides' literal rule differ. The
honest experiment therefore has two axes, the step size of each learner and the weight of
the haptic term against the visual one, and here both are swept:

1. **Step-size sensitivity** (:mod:`.plan`'s round ``curves``): every learner
   (:data:`~.plan.LEARNERS`) on a log grid of alpha around its table's value, 30 *tuning*
   seeds, both reward conditions, returns in deg.
2. **The tuned comparison** (round ``tuned``): each learner at the alpha that did best on
   the tuning seeds, per condition, on 30 fresh *evaluation* seeds; claim 1 is tested there.
3. **The haptic weight** (rounds ``haptic_tune`` and ``haptic``): the visual-haptic
   condition at weights ``w = k_H / k_V`` (r_stepV in deg) and two readings of the haptic
   reference pK', each learner re-tuned per weight; claim 2 is the VH/V ratio along w.

One job (:mod:`.app`) trains one learner at one setting; a round is a Hydra multirun over
the jobs of a plan file, on any launcher; :mod:`.command` runs the rounds in order and
:mod:`.report` reads them into tables and :mod:`.plots` draws them (``pushpath sensitivity``).
"""
