"""The whole body's angular momentum, and the ZMP shift that lets the CoM move as the LIPM plans.

The LIPM (9) assumes no angular momentum about the CoM.  The whole body has some: the swing leg moves
half a metre forward under the CoM in 0.6 s, the arms and the torso follow the IK.  With the
centroidal angular momentum ``L`` (world axes, about the CoM), the moment balance about a ZMP ``p`` on
the ground under a CoM at height ``h`` gives

    c''_x = omega^2 (c_x - p_x) - L'_y / (m h),    c''_y = omega^2 (c_y - p_y) + L'_x / (m h),

so a robot whose ZMP tracks the plan's CoP ``p_ref`` accelerates its CoM by ``-L'_y / (m h)`` more
than the plan (x), a phase-locked error of the one-step error ``w`` (at 0.3 m/s its x velocity swings
by +-40 mm/s over a step, 0.95 correlated with ``-Delta L_y / (m h)``; ``docs/walking.md``, Angular
momentum).  The ZMP that gives the plan's CoM acceleration is instead

    p = p_ref + (-L'_y, L'_x) / (m g)                                             (the shift)

(the ZMP with angular momentum; Kajita et al. 2003, resolved momentum control).
:class:`AngularMomentumFeedforward` computes ``L`` of the IK's model over each control period (the
configurations the servos are sent to, whose rate is known exactly where a measured one would be noisy),
differentiates it over one period, optionally low-passes it, and gives the shift; the stabilizer adds it
to the ZMP it tracks (:class:`~humanoid_srf.walking.stabilizer.Stabilizer`).  The plan, its constraints
and its certificate are untouched: the shift is how the whole body realises the LIPM the MPC planned.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from humanoid_srf.params import GRAVITY

__all__ = ["AngularMomentumFeedforward", "zmp_shift"]


def zmp_shift(momentum_rate: np.ndarray, mass: float, gravity: float = GRAVITY) -> np.ndarray:
    """The ZMP shift (2,) [m] ``(-L'_y, L'_x) / (m g)`` of a centroidal angular momentum rate
    ``momentum_rate`` (3,) [N m] (module docstring)."""
    weight = mass * gravity
    return np.array([-momentum_rate[1] / weight, momentum_rate[0] / weight])


@dataclass
class AngularMomentumFeedforward:
    """The ZMP shift of the IK model's angular momentum rate, updated once per control period.

    Attributes:
        model: the Pinocchio model (the IK's).
        dt: the control period [s].
        share: the fraction of the shift given [-] (0: none, 1: all; ``StabilizerGains.angular_momentum``).
        time_constant: of the first-order low-pass on the momentum rate [s] (0: none).
    """

    model: pin.Model
    dt: float
    share: float = 1.0
    time_constant: float = 0.0
    _data: pin.Data = field(init=False, repr=False)
    _mass: float = field(init=False, repr=False)
    _momentum: np.ndarray | None = field(default=None, init=False, repr=False)
    _rate: np.ndarray = field(default_factory=lambda: np.zeros(3), init=False, repr=False)

    def __post_init__(self) -> None:
        self._data = self.model.createData()
        self._mass = float(sum(inertia.mass for inertia in self.model.inertias))

    def update(self, q_previous: np.ndarray, q: np.ndarray) -> None:
        """One control period from ``q_previous`` to ``q`` (the IK's configurations): the angular
        momentum over it (the velocity of the period at ``q``), its rate against the period before."""
        velocity = pin.difference(self.model, q_previous, q) / self.dt
        momentum = pin.computeCentroidalMomentum(self.model, self._data, q, velocity).angular.copy()
        if self._momentum is not None:
            rate = (momentum - self._momentum) / self.dt
            if self.time_constant > 0.0:
                rate = self._rate + self.dt / (self.time_constant + self.dt) * (rate - self._rate)
            self._rate = rate
        self._momentum = momentum

    @property
    def momentum(self) -> np.ndarray:
        """The last angular momentum (3,) [N m s] (zeros before the first period)."""
        return np.zeros(3) if self._momentum is None else self._momentum.copy()

    @property
    def rate(self) -> np.ndarray:
        """The last angular momentum rate (3,) [N m] (zeros before the second period)."""
        return self._rate.copy()

    @property
    def shift(self) -> np.ndarray:
        """``share`` times the ZMP shift (2,) [m] of the last rate (:func:`zmp_shift`)."""
        return self.share * zmp_shift(self._rate, self._mass)
