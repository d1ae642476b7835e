"""Push geometry: how far the fingertip and the object actually travel along the push.

A push ``[theta, alpha, P_l]`` moves the pusher's mount *set-point* by ``P_l`` mm along
``d(theta, alpha)`` (:func:`~pushpath.scene.geometry.direction`); the fingertip follows
through the compliant mount (``scene.physics.pusher_stiffness_n_per_m``) and stops short of
it by the spring's deflection. A push row (:meth:`~pushpath.scene.result.PushResult.as_row`,
one line of the density data set) records the tip's actual displacement
``pusher_tip_{x,y,z}_mm`` and the object's ``displacement_{x,y,z}_mm`` (palm frame, mm);
:func:`push_travel` projects both on ``d`` and :func:`travel_summary` reads the result.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .geometry import directions

AXES = ("x", "y", "z")
TRAVEL_COLUMNS = (
    "tip_travel_mm",
    "tip_travel_fraction",
    "tip_off_direction_mm",
    "object_travel_mm",
)
"""The columns :func:`push_travel` adds."""


def push_travel(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` (push rows) with the travel along the commanded direction added.

    Needs ``theta_deg, alpha_deg, length_mm``, ``pusher_tip_{x,y,z}_mm`` and
    ``displacement_{x,y,z}_mm``. Adds, per row (mm unless stated):

    * ``tip_travel_mm``: the tip's displacement projected on the unit direction d;
    * ``tip_travel_fraction``: ``tip_travel_mm / length_mm`` (1 = the tip followed its
      set-point all the way; NaN for a zero length);
    * ``tip_off_direction_mm``: the magnitude of the tip's displacement across d;
    * ``object_travel_mm``: the object centre's displacement projected on d.
    """
    d = directions(frame.theta_deg.to_numpy(), frame.alpha_deg.to_numpy())
    tip = frame[[f"pusher_tip_{a}_mm" for a in AXES]].to_numpy(float)
    obj = frame[[f"displacement_{a}_mm" for a in AXES]].to_numpy(float)
    along = np.einsum("ij,ij->i", tip, d)
    length = frame.length_mm.to_numpy(float)
    with np.errstate(divide="ignore", invalid="ignore"):
        fraction = np.where(length > 0, along / length, np.nan)
    return frame.assign(
        tip_travel_mm=along,
        tip_travel_fraction=fraction,
        tip_off_direction_mm=np.linalg.norm(tip - along[:, None] * d, axis=1),
        object_travel_mm=np.einsum("ij,ij->i", obj, d),
    )


def travel_summary(frame: pd.DataFrame) -> dict[str, float | int]:
    """The travel of a set of pushes, over its valid ones (``valid`` column), in mm.

    ``frame``: push rows, with or without :func:`push_travel`'s columns. Keys:
    ``n_pushes`` (valid), ``mean_fraction`` (mean ``tip_travel_fraction``), ``longest_mm``
    (the longest commanded ``P_l``), ``mean_fraction_at_longest``,
    ``mean_tip_travel_at_longest_mm`` and ``max_tip_travel_at_longest_mm`` (at that
    length), ``straight_tip_travel_at_longest_mm``
    (mean over the rows with theta = alpha = 0 at that length; NaN if there are none),
    ``max_object_travel_mm`` (over all valid pushes), ``max_tip_off_direction_mm``.
    """
    if not set(TRAVEL_COLUMNS) <= set(frame.columns):
        frame = push_travel(frame)
    ok = frame[frame.valid.astype(bool)]
    longest = float(ok.length_mm.max())
    at_longest = ok[ok.length_mm == longest]
    straight = at_longest[(at_longest.theta_deg == 0) & (at_longest.alpha_deg == 0)]
    return {
        "n_pushes": len(ok),
        "mean_fraction": float(ok.tip_travel_fraction.mean()),
        "longest_mm": longest,
        "mean_fraction_at_longest": float(at_longest.tip_travel_fraction.mean()),
        "mean_tip_travel_at_longest_mm": float(at_longest.tip_travel_mm.mean()),
        "max_tip_travel_at_longest_mm": float(at_longest.tip_travel_mm.max()),
        "straight_tip_travel_at_longest_mm": float(straight.tip_travel_mm.mean()),
        "max_object_travel_mm": float(ok.object_travel_mm.max()),
        "max_tip_off_direction_mm": float(ok.tip_off_direction_mm.max()),
    }
