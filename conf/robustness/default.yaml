# Notebook 07 (issue 12): how far the conclusions carry. Every variant is the canonical config
# with scene overrides; nothing here is tuned to make a claim hold.
defaults:
  - schema
  - _self_

# decided here: the scene's 300 N/m and two stiffer mounts. The stiffest is where the tip
# follows at least 80% of the commanded travel on average over the grid (issue 12): measured
# 79.7% at 3000 N/m, 83.6% at 4000 N/m; dt sqrt(k/m) = 0.8 on the 25 g fingertip, within the
# explicit mount spring's bound of 1 (scene.physics checks it)
pusher_stiffnesses_n_per_m: [300.0, 1000.0, 4000.0]
# the study's default (fixed + spring) against its "enhanced" hybrid rule P2 = -S_O2
support_models: [fixed_spring, hybrid]
objects: [box, bottle, coffee_pack, foam, remote]
object_support: hybrid  # the study's enhanced support model
# the tuned comparison's arms (issue 20): NAC at its table's step, REINFORCE at its tuned step
# (at the table's 0.005 with returns in deg REINFORCE does not learn, so nothing would carry)
reading_arms: [nac_standard, reinforce_tuned]
# decided here: 10 learners per arm and condition (the canonical comparison has 30), so that
# step 07's 8 readings fit its time goal (4 min); fewer learners give wider intervals, so a
# claim can be inconclusive here that 30 learners would decide
n_seeds: 10
# REINFORCE visual-only: the arm and condition whose paths step 06 also takes to physics
transfer_agent: reinforce
transfer_condition: visual
# decided here, as the claim tests' rule (a group that learns in under half its runs is not
# tested): a cell whose mean rests on under half its paths is shown, marked, and left out of
# the own-object and other-object averages
transfer_min_valid_share: 0.5
surrogates: [rbfn, gp, thin_plate]  # the study's RBFN first, then the two standard regressors
offgrid_pushes: 100  # decided here: 100 fresh pushes give RMSEs to about +-7% (1/sqrt(2N))
offgrid_seed: 12  # decided here: apart from the learners' seeds 0..29
fine_step_deg: 7.5  # half the study's 15 deg: the peak lies between the 15 deg nodes
n_workers: 0
