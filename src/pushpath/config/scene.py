"""Scene schema: the pybullet in-hand push scene (palm, fingertips, object, pushes).

Values live in ``conf/scene/{object,support,physics}/*.yaml``; these dataclasses
are the schema (every field has a one-line doc with its unit and its allowed
range). Units at the config level are mm, deg, g, N/m, s; the scene converts
to SI inside.

Frames (used by every doc below): the palm frame is the world frame. Its
origin is on the palm surface under the object's centre, ``z`` is the palm
normal (up, away from the palm), ``x`` is the pusher's nominal push direction
(the pusher sits on the object's ``-x`` face and pushes towards ``+x``), ``y``
completes a right-handed frame. Object faces are named in this frame at the
initial pose: ``+x`` is the face whose outward normal is ``+x``, and so on.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .fields import ConfigError, param

SUPPORT_MODELS = ("fixed", "fixed_spring", "two_fixed", "hybrid")
OBJECTS = ("box", "bottle", "remote", "coffee_pack", "foam")
SHAPES = ("box", "cylinder")
FACES = ("+x", "-x", "+y", "-y")
SUPPORT_KINDS = ("none", "fixed", "spring", "hybrid")
PUSHER_FACE = "-x"


@dataclass
class ObjectConfig:
    """The grasped object: shape, size, mass, surface and the AprilTag on its top face."""

    name: str = param("object model", choices=OBJECTS)
    shape: str = param("collision primitive", choices=SHAPES)
    size_mm: list[float] = param(
        "bounding box [x, y, z] in mm (cylinder: [diameter, diameter, height], upright)",
        gt=0.0,
        le=300.0,
        length=3,
    )
    mass_g: float = param("mass, g", gt=0.0, le=1000.0)
    lateral_friction: float = param("Coulomb friction coefficient of the object surface", ge=0.0)
    spinning_friction: float = param("torsional friction about the contact normal, m", ge=0.0)
    rolling_friction: float = param("rolling friction, m", ge=0.0)
    contact_stiffness_n_per_m: float = param(
        "soft-contact stiffness of the object surface, N/m (0 = rigid contact)", ge=0.0
    )
    contact_damping_n_s_per_m: float = param(
        "soft-contact damping of the object surface, N s/m (used when stiffness > 0)", ge=0.0
    )
    grasp_height_mm: float = param(
        "height of the finger contacts above the palm surface, mm", gt=0.0
    )
    max_penetration_mm: float = param(
        "validity bound: deepest finger-object penetration after a push, mm "
        "(soft objects compress, so their bound is larger)",
        gt=0.0,
    )
    tag_size_mm: float = param("side of the AprilTag's black square on the top face, mm", gt=0.0)

    def check(self, prefix: str) -> None:
        x, y, z = self.size_mm
        if self.shape == "cylinder" and x != y:
            raise ConfigError(
                f"{prefix}size_mm={self.size_mm}: a cylinder needs [diameter, diameter, height]"
            )
        if self.grasp_height_mm >= z:
            raise ConfigError(
                f"{prefix}grasp_height_mm={self.grasp_height_mm} must be below the object's "
                f"height size_mm[2]={z}"
            )
        # the tag with its one-module white border (10/8 of the black square) must fit on top
        room = min(x, y) / 1.25 if self.shape == "box" else x / (1.25 * 2**0.5)
        if self.tag_size_mm > room:
            raise ConfigError(
                f"{prefix}tag_size_mm={self.tag_size_mm} does not fit on the top face "
                f"(at most {room:.1f} mm)"
            )


@dataclass
class SupportConfig:
    """The support fingers: s1 (thumb role, BioTac index 2) and s2 (ring role, index 4).

    Each support is a capsule fingertip on a Cartesian spring-damper mount,
    touching the middle of an object face at ``grasp_height_mm`` (shifted
    along the face by its offset), its set-point preloaded into the face.
    """

    name: str = param("support model", choices=SUPPORT_MODELS)
    s1_face: str = param("object face touched by the fixed support s1", choices=FACES)
    s1_offset_mm: float = param(
        "s1 contact shift along its face, horizontal, mm (towards +x or +y)", ge=-100.0, le=100.0
    )
    s1_stiffness_n_per_m: float = param(
        "s1 mount stiffness per axis, N/m ('held stiff': about 10x the pusher's)",
        gt=0.0,
        le=20000.0,
    )
    s2_kind: str = param(
        "second support: none, fixed (s1's stiffness), spring (Ks) or hybrid "
        "(spring whose set-point moves with minus the object's velocity at its contact)",
        choices=SUPPORT_KINDS,
    )
    s2_face: str = param("object face touched by s2 (ignored when s2_kind is none)", choices=FACES)
    s2_offset_mm: float = param(
        "s2 contact shift along its face, horizontal, mm", ge=-100.0, le=100.0
    )
    spring_stiffness_n_per_m: float = param(
        "Ks: the spring support's mount stiffness per axis, N/m", gt=0.0, le=20000.0
    )
    s1_preload_mm: float = param(
        "s1 set-point sits this far inside its face at the start, mm", ge=0.0, le=10.0
    )
    s2_preload_mm: float = param(
        "s2 set-point sits this far inside its face at the start (the grasp preload), mm",
        ge=0.0,
        le=10.0,
    )
    damping_ratio: float = param("support mount damping ratio (1 = critical)", ge=0.0, le=2.0)
    hybrid_gain: float = param(
        "hybrid model: set-point velocity = -gain * tangential object velocity at s2's contact",
        ge=0.0,
        le=5.0,
    )

    def check(self, prefix: str) -> None:
        faces = [self.s1_face] + ([self.s2_face] if self.s2_kind != "none" else [])
        if PUSHER_FACE in faces:
            raise ConfigError(
                f"{prefix}: the pusher sits on the {PUSHER_FACE} face; supports need another one "
                f"(got s1_face={self.s1_face}, s2_face={self.s2_face})"
            )
        if len(set(faces)) != len(faces):
            raise ConfigError(f"{prefix}s2_face={self.s2_face} is already used by s1_face")


@dataclass
class PhysicsConfig:
    """Simulation, palm, fingertips, pusher, push execution and validity bounds."""

    timestep_s: float = param("fixed simulation time step, s", gt=0.0, le=0.01)
    solver_iterations: int = param("constraint solver iterations per step", ge=1, le=1000)
    gravity_m_s2: float = param("gravity along -z (palm normal), m/s^2", ge=0.0, le=20.0)
    settle_s: float = param("settle time of the initial grasp before it is saved, s", gt=0.0)
    push_speed_mm_s: float = param("speed of the pusher's set-point along the push, mm/s", gt=0.0)
    push_settle_s: float = param("settle time after the set-point stops, s", ge=0.0)
    palm_size_mm: list[float] = param(
        "palm slab [x, y, thickness], mm", gt=0.0, le=1000.0, length=3
    )
    palm_friction: float = param("palm surface friction coefficient", ge=0.0)
    palm_contact_stiffness_n_per_m: float = param(
        "elastic palm: soft-contact stiffness, N/m", gt=0.0
    )
    palm_contact_damping_n_s_per_m: float = param(
        "elastic palm: soft-contact damping, N s/m", ge=0.0
    )
    finger_radius_mm: float = param("capsule fingertip radius (BioTac-sized), mm", gt=0.0, le=20.0)
    finger_length_mm: float = param(
        "capsule fingertip cylinder length (axis along the approach), mm", ge=0.0, le=60.0
    )
    finger_mass_g: float = param(
        "fingertip mass, g (links need mass for true contact forces)", gt=0.0
    )
    slider_mass_g: float = param("mass of each of the two mount slider links, g", gt=0.0)
    finger_friction: float = param("fingertip skin friction coefficient", ge=0.0)
    pusher_stiffness_n_per_m: float = param(
        "pusher (index finger) mount stiffness per axis, N/m", gt=0.0, le=20000.0
    )
    pusher_damping_ratio: float = param("pusher mount damping ratio (1 = critical)", ge=0.0, le=2.0)
    pusher_preload_mm: float = param(
        "pusher set-point sits this far inside the -x face at the start, mm", ge=0.0, le=10.0
    )
    pusher_offset_mm: float = param(
        "pusher contact shift along the -x face towards +y, mm", ge=-100.0, le=100.0
    )
    theta_range_deg: list[float] = param(
        "allowed push direction theta (in the palm plane, + towards +y), [min, max] deg",
        ge=-90.0,
        le=90.0,
        length=2,
    )
    alpha_range_deg: list[float] = param(
        "allowed push tilt alpha (+ = down into the palm), [min, max] deg",
        ge=-90.0,
        le=90.0,
        length=2,
    )
    max_length_mm: float = param("longest allowed push P_l, mm", gt=0.0, le=50.0)
    max_displacement_mm: float = param(
        "validity bound: object centre displacement after a push, mm", gt=0.0
    )
    max_rotation_deg: float = param(
        "validity bound: object rotation angle after a push, deg", gt=0.0
    )
    max_speed_m_s: float = param("blow-up bound: object speed after a push, m/s", gt=0.0)
    min_support_force_n: float = param(
        "a support whose summed normal force is below this has lost contact, N", ge=0.0
    )

    def check(self, prefix: str) -> None:
        for key in ("theta_range_deg", "alpha_range_deg"):
            low, high = getattr(self, key)
            if low > high:
                raise ConfigError(f"{prefix}{key}={[low, high]}: min must not exceed max")
        omega_dt = (
            self.timestep_s
            * (max(self.pusher_stiffness_n_per_m, 1.0) / (self.finger_mass_g * 1e-3)) ** 0.5
        )
        if omega_dt > 1.0:
            raise ConfigError(
                f"{prefix}timestep_s={self.timestep_s}: the explicit pusher spring needs "
                f"dt*sqrt(k/m) <= 1 (got {omega_dt:.2f}); lower the time step or stiffness"
            )


@dataclass
class SceneConfig:
    """The in-hand push scene: support model, object and physics settings."""

    support: SupportConfig = field(default_factory=SupportConfig)
    object: ObjectConfig = field(default_factory=ObjectConfig)
    physics: PhysicsConfig = field(default_factory=PhysicsConfig)

    def check(self, prefix: str) -> None:
        m = self.physics.finger_mass_g * 1e-3
        stiff = max(self.support.s1_stiffness_n_per_m, self.support.spring_stiffness_n_per_m)
        omega_dt = self.physics.timestep_s * (stiff / m) ** 0.5
        if omega_dt > 1.0:
            raise ConfigError(
                f"{prefix}support: mount stiffness {stiff} N/m with timestep_s="
                f"{self.physics.timestep_s} and finger_mass_g={self.physics.finger_mass_g} the "
                f"explicit mount spring needs dt*sqrt(k/m) <= 1 (got {omega_dt:.2f})"
            )


GROUP_SCHEMAS = [
    ("scene/support", "schema", SupportConfig),
    ("scene/object", "schema", ObjectConfig),
    ("scene/physics", "schema", PhysicsConfig),
]
