# Notebooks 04 and 05's reports (decided here, not in the slides): what they show, not how
# the agents learn.
defaults:
  - schema
  - _self_

# Learning curves smoothed over one batch for an agent that learns in batches (NAC: the m
# episodes of a batch share one policy), else over 50 episodes; the code caps the window at
# a tenth of the budget.
curve_window: ${oc.select:agent.batch_size,50}
# Notebook 04's sensitivity runs divide the table's learning rate by 10 and by 100.
sensitivity_rate_factors: [10, 100]
# Notebook 05's sensitivity runs add m = 15 (the 21-unknown fit leans on the ridge) and
# m = 50 (half as many updates).
sensitivity_batch_sizes: [15, 50]
