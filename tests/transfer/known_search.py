"""A straight-push response whose best push is known, for the search's tests and the
transfer figure's."""

from __future__ import annotations


def known_response(theta: float, alpha: float) -> dict:
    """A concave r_stepV peaked at (12.3, -7.8) deg, 5 deg there; invalid for alpha > 50."""
    value = 5.0 - 0.01 * ((theta - 12.3) ** 2 + 2.0 * (alpha + 7.8) ** 2)
    return {
        "theta_deg": theta,
        "alpha_deg": alpha,
        "length_mm": 10.0,
        **{"roll_deg": 0.0, "pitch_deg": 0.0, "yaw_deg": value},
        "r_stepV": value,
        "valid": alpha <= 50.0,
    }


BOX = ((-60.0, 60.0), (-60.0, 60.0))
"""The search box of those tests, (theta, alpha) in deg."""
