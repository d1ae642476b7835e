"""One module per notebook: the computations a pipeline step runs and the figures it draws."""
