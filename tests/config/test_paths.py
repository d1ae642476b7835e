"""Where the config tree is found: inside the package, and a one-line error without it."""

from __future__ import annotations

import pytest

from pushpath.config import CONF_DIR, REPO_ROOT, ConfigError, compose_config
from pushpath.config.paths import PACKAGE_DIR


def test_the_package_config_tree_is_the_checkouts_conf():
    assert (PACKAGE_DIR / "conf").resolve() == CONF_DIR == REPO_ROOT / "conf"
    assert (CONF_DIR / "config.yaml").is_file()


def test_a_folder_without_the_config_tree_is_a_one_line_error_naming_the_fix(tmp_path):
    with pytest.raises(ConfigError, match="config tree not found: .* reinstall") as error:
        compose_config([], conf_dir=tmp_path)
    assert "\n" not in str(error.value) and str(tmp_path) in str(error.value)
