"""The shared figures' words and encodings (pushpath.plotting)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import pandas as pd

from pushpath.plotting import panel_title, plot_median_curves


def test_panel_titles_name_the_quantity_and_its_unit():
    assert panel_title("length_mm", 2.0) == "length = 2 mm"
    assert panel_title("depth_mm", 14.0) == "depth = 14 mm"
    assert panel_title("theta_deg", 45.0) == "theta = 45 deg"
    assert panel_title("beta", 0.5) == "beta = 0.5"


def test_a_visual_haptic_curve_on_its_visual_twin_stays_visible():
    """NAC learns alike under both rewards: its two medians coincide, so the visual-haptic
    one is dashed over the solid visual one (both in the legend, both seen)."""
    rows = [
        {"label": f"NAC {c}", "condition": c, "episode": e, "x_median": e, "x_q25": e, "x_q75": e}
        for c in ("visual", "visual_haptic")
        for e in range(5)
    ]
    fig = plot_median_curves(pd.DataFrame(rows), "x", "x")
    styles = {line.get_label(): line.get_linestyle() for line in fig.axes[0].get_lines()}
    assert styles["NAC visual"] == "-" and styles["NAC visual_haptic"] == "--"
    plt.close(fig)
