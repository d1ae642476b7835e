"""pushpath: learning in-hand push manipulation, rebuilt end to end.

Importing it registers the Gymnasium envs ``pushpath/SurrogatePush-v0`` and
``pushpath/BulletPush-v0`` (:mod:`pushpath.registration`).
"""

from .registration import register_envs

__version__ = "0.1.0"

register_envs()
