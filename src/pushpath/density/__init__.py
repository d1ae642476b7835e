"""The density push experiment: the grid, its runner, and the versioned data set."""

from .dataset import DatasetError, dataset_config_hash, load_dataset, save_dataset
from .grid import GridPush, grid_pushes
from .runner import run_grid

__all__ = [
    "DatasetError",
    "GridPush",
    "dataset_config_hash",
    "grid_pushes",
    "load_dataset",
    "run_grid",
    "save_dataset",
]
