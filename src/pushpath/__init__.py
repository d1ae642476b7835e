"""pushpath: learning in-hand push manipulation, rebuilt end to end.

Importing it pins the math libraries' CPU-dependent code paths for this process and the
processes it starts (:mod:`pushpath.numerics`: before anything loads torch or numpy) and
registers the Gymnasium envs ``pushpath/SurrogatePush-v0`` and ``pushpath/BulletPush-v0``
(:mod:`pushpath.registration`).
"""

from .numerics import apply_pins

apply_pins()

from .registration import register_envs  # noqa: E402  (after the pins: it loads torch)

__version__ = "0.1.0"

register_envs()
