"""The presets: named configurations (``--preset NAME``), each a :class:`~humanoid_srf.params.types.
WalkingConfig` built from its robot's spec (``models/<robot>/robot.toml``: the sole box, the CoM height
and the regions) and the MPC's timing, which is the preset's."""

from __future__ import annotations

import dataclasses

from humanoid_srf.disturbance import DisturbanceBox
from humanoid_srf.params.spec import builtin_spec
from humanoid_srf.params.types import (
    ConfigError,
    CostWeights,
    MPCParameters,
    Polygon,
    RobotGeometry,
    WalkingConfig,
)


def hrp2() -> WalkingConfig:
    """Table I of the paper (HRP-2).  Regions derived from L = 0.3 m and delta = 0.2 m:

    * C: the square of side L centred on the support foot (contains the 0.24 x 0.14 m foot);
    * S: forward/backward reach +-L/2, lateral offset from the sole width f_w (no-crossing bound: the
      soles never overlap) to 2 delta - f_w (symmetric about delta).

    HRP-2 has no simulated robot (``robot.model = "hrp2"`` has no spec in ``models/``): the preset is
    for ``verify``, ``simulate`` and ``sweep``, and ``walk`` refuses it.
    """
    length, width, reach, delta = 0.24, 0.14, 0.3, 0.2
    robot = RobotGeometry(
        name="hrp2",
        com_height=0.8,
        sole=Polygon.centred_rectangle(length, width),
        com_region=Polygon.centred_rectangle(reach, reach),
        step_region=Polygon.rectangle(-reach / 2, reach / 2, width, 2 * delta - width),
        feet_separation=delta,
        model="hrp2",
    )
    mpc = MPCParameters(sampling_time=0.1, horizon=16, steps=2, step_duration=0.8)
    return WalkingConfig(robot, mpc).validate()


#: The cost of the walking presets.  CoP weight 10 (not 1e-2) keeps the planned CoP near the sole centre
#: (the full robot's CoP departs from the LIPM's by a few cm, which a plan riding the sole edges cannot
#: absorb); footstep weight 10 makes the steps follow the nominal step of the command (lateral walking);
#: 30 or 100 follow it better sideways but take step adjustment away from balance (falls after a stop).
#: Measured on Talos; on G1 a CoP weight of 30 or 100 falls within 5 s.
WALKING_WEIGHTS = CostWeights(cop=10.0, footstep=10.0)


def walking_preset(robot: str, step_duration: float, horizon: int = 16) -> WalkingConfig:
    """The walking configuration of the robot ``robot`` of ``models/``: its spec's geometry
    (:meth:`~humanoid_srf.params.spec.RobotSpec.geometry`), T = 0.1 s, ``horizon`` samples, m = 2 steps
    of ``step_duration`` [s], the CoM at rest at N (``"rest"``, invariant) and :data:`WALKING_WEIGHTS`."""
    mpc = MPCParameters(
        sampling_time=0.1,
        horizon=horizon,
        steps=2,
        step_duration=step_duration,
        terminal="rest",
        weights=WALKING_WEIGHTS,
    )
    return WalkingConfig(builtin_spec(robot).geometry(), mpc).validate()


def talos_nominal() -> WalkingConfig:
    """The paper's nominal formulation on Talos of example-robot-data (``talos_reduced.urdf``): the sole
    box, CoM height and regions of ``models/talos/robot.toml`` (their reasons are there, and in
    ``docs/walking.md``, Regions that fit Talos), with 0.8 s steps, N = 16 samples of 0.1 s and m = 2
    steps, the CoM at rest at N, the cost :data:`WALKING_WEIGHTS`, D = 0 and the default Theta.

    Its certificate is nominal: it covers no one-step error.  :func:`talos`, the default, is this MPC
    tightened for and certified against :data:`TALOS_DISTURBANCE`.
    """
    return _renamed(walking_preset("talos", step_duration=0.8), "talos_nominal")


def _renamed(config: WalkingConfig, name: str) -> WalkingConfig:
    return dataclasses.replace(config, robot=dataclasses.replace(config.robot, name=name))


#: The disturbance box of :func:`talos` [m, m/s, m/s^2 per axis: c, c', c''], with a box of
#: its own for the transitions at a foot switch (whose error holds the landing error of the new
#: foot).  Sized from the one-step errors of walks (``humanoid-srf walk --preset talos --summary
#: s.json``: ``switch_disturbance_max``, ``disturbance_max_by_sample``; 20 s at 0.3 and 0.45 m/s,
#: (0.3, +-0.1 / -0.15) m/s, 0.15 m/s sideways, three 60 s random timelines with yaw, seeds 7, 21,
#: 33) and of the model-error campaign (``campaign --preset talos --cases 200 --duration 10 --seed
#: 0``: payload, masses, gains, friction, velocity noise, latency), with the loop's velocity observer
#: (Talos's gain 0.05), CoM offset observer (4 steps) and command acceleration (0.1 m/s^2).  c'' is 0:
#: the loop plans from the plan's own acceleration.  A position error costs the MPC more than a
#: velocity error (it moves the CoP of the next plan's first sample, p = c - c''/omega^2, which no
#: control can move back); the velocity half-widths keep room for the sensor noise the observer
#: passes (0.05 of it per sample: 5 mm/s for the campaign's noisiest 30 mm/s), and the position ones
#: for the campaign's model errors: a box of x (3.1 mm, 5 mm/s), y (3.3 mm, 5 mm/s), switch x (7.5
#: mm, 5 mm/s), y (9.5 mm, 5.5 mm/s), which holds the walks alone but two timeline samples, holds the
#: campaign's median case and needs 1.3 times itself for its 90th percentile.  y (5 mm, 5.5 mm/s)
#: with a switch y velocity of 6 mm/s empties W at ``right:0/2`` turned by -0.3 then -0.2 rad: y is
#: at the capacity of turning.
#: The tightening of the box is designed for 1.6 y (``design``): the slack the robust proof of a
#: turned step entering the horizon needs is absolute; the switch box, whose transitions all hold at
#: 1.01 (its design), keeps 1.26.  Certified radius 1.01 at all 802 transitions of turning.
#: ``docs/robust.md``, Sizing D.
TALOS_DISTURBANCE = DisturbanceBox(
    x=(0.0055, 0.0055, 0.0),
    y=(0.0046, 0.005, 0.0),
    switch=DisturbanceBox(x=(0.0085, 0.0055, 0.0), y=(0.0095, 0.0055, 0.0), design=(1.01, 1.26)),
    design=(1.01, 1.6),
)


def robust(base: WalkingConfig, name: str, disturbance: DisturbanceBox) -> WalkingConfig:
    """``base`` renamed ``name``, with its MPC tightened for, and certified against, ``disturbance``,
    and the paper's terminal constraint (13) (``"capture_point"``) instead of ``"rest"`` (see
    :func:`talos` for why)."""
    robot = dataclasses.replace(base.robot, name=name)
    mpc = dataclasses.replace(base.mpc, terminal="capture_point")
    return WalkingConfig(robot, mpc, disturbance).validate()


def talos() -> WalkingConfig:
    """The default: Talos (:func:`talos_nominal`'s robot, steps and horizon) with its MPC tightened
    for, and certified against, :data:`TALOS_DISTURBANCE`, and the paper's terminal constraint (13)
    (``"capture_point"``) instead of ``"rest"``: with the CoM at rest at N, the phase whose last step
    carries one sample before N has no lateral room left for the tightening (a lateral box of (1 mm,
    12 mm/s) empties W there), while (13) asks only for the capture point on the last foot.  (13) alone
    is not invariant (the nominal MPC with it fails (6) by 3e-7 m); the tightening's margins absorb
    that, and the certificate proves it at every transition.

    Its walks turn by the default Theta (0, +-0.1, +-0.2, +-0.3 rad per step): the certificate of
    turning holds robustly at all 802 transitions (cycle and stop), certified radius 1.01."""
    return robust(talos_nominal(), "talos", TALOS_DISTURBANCE)


#: Chamfer [m] of the two toe corners of :func:`talos_hexagonal` (along each edge).
TALOS_TOE_CHAMFER = 0.03


def talos_hexagonal() -> WalkingConfig:
    """:func:`talos_nominal` with a hexagonal sole: the two toe corners chamfered by :data:`TALOS_TOE_CHAMFER`
    (rows ``x +- y <= L/2 + W/2 - chamfer``), so that the CoP constraint (10) couples x and y and the
    verifier cannot split W_kappa by axis (its coupled, exact method certifies it).  Everything else is
    the talos_nominal preset."""
    base = talos_nominal()
    half_l, half_w = builtin_spec("talos").sole.half_size
    toe = half_l + half_w - TALOS_TOE_CHAMFER
    sole = Polygon(
        A=((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0), (1.0, 1.0), (1.0, -1.0)),
        b=(half_l, half_l, half_w, half_w, toe, toe),
    )
    robot = dataclasses.replace(base.robot, name="talos_hexagonal", sole=sole)
    return WalkingConfig(robot, base.mpc).validate()


def g1() -> WalkingConfig:
    """Unitree G1 of example-robot-data (``g1_29dof_rev_1_0.urdf``): the sole box, CoM height and
    regions of ``models/g1/robot.toml`` (their reasons are there), with the talos_nominal preset's cost and
    terminal constraint and a step timing for its size.

    Steps of 0.7 s: the LIPM time constant ``sqrt(h / g)`` is 0.259 s at 0.66 m against Talos's 0.294 s
    at 0.85 m, and Talos's 0.8 s steps scaled by their ratio (Froude similarity, ``t ~ sqrt(h)``) are
    0.70 s.  T = 0.1 s as for Talos (a step is P = 7 samples), m = 2 steps, and N = 16 samples (1.6 s,
    Talos's horizon): with N = 14 = 2 P the exact verifier refutes strong recursive feasibility at the
    ``new_step`` transitions by 1.3 mm (the CoP, step and terminal rows relaxed), with N = 15 at a
    ``switch`` by 1.2 mm; N = 16 holds, at every transition of the cycle and of a stop (N = 21 too).
    """
    return walking_preset("g1", step_duration=0.7)


PRESETS = {
    "hrp2": hrp2,
    "talos": talos,
    "talos_nominal": talos_nominal,
    "talos_hexagonal": talos_hexagonal,
    "g1": g1,
}


def preset(name: str) -> WalkingConfig:
    """The configuration of the preset ``name`` (a :class:`ConfigError` naming ``preset`` if unknown)."""
    try:
        return PRESETS[name]()
    except KeyError:
        raise ConfigError("preset", f"unknown preset {name!r}; known: {', '.join(sorted(PRESETS))}") from None


__all__ = [
    "PRESETS",
    "TALOS_DISTURBANCE",
    "TALOS_TOE_CHAMFER",
    "WALKING_WEIGHTS",
    "g1",
    "hrp2",
    "preset",
    "robust",
    "talos",
    "talos_hexagonal",
    "talos_nominal",
    "walking_preset",
]
