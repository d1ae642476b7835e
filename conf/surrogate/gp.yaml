# A Gaussian process per approximator (scikit-learn), refitted from the density data set
# where it is used. Decided here: the kernel and its starting values are notebook 03's GP
# baseline (src/pushpath/surrogate/baselines.py builds both from this file), so this
# simulator is the regressor that comparison scores; the hyper-parameters are then fitted
# by maximum likelihood from these starting values.
defaults:
  - gp_schema
  - _self_

kind: gp
constant_value: 1.0
length_scales: [0.5, 0.5, 0.5]  # half the normalised input range [-1, 1]
noise_level: 1.0e-2
normalize_y: true
restarts: 0  # scikit-learn's default: one optimisation from the values above
seed: 0  # as rbfn.fit_seed
