# A thin-plate spline per approximator (scipy's RBFInterpolator), refitted from the density
# data set where it is used. Decided here: the smoothing is chosen as notebook 03's
# comparison chooses it, per approximator by held-out RMSE on the same grouped folds as
# the RBFN (rbfn.folds, rbfn.fit_seed) over the same candidates, so this simulator is the
# interpolator that comparison scores.
defaults:
  - thin_plate_schema
  - _self_

kind: thin_plate
smoothings: ${rbfn.interpolator_smoothings}
