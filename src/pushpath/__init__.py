"""pushpath: learning in-hand push manipulation, rebuilt end to end."""

__version__ = "0.1.0"
