"""The CoM offset observer: where the robot's centre of mass is against its model's.

A payload, or link masses other than the model's, put the robot's CoM ``c`` a horizontal offset
``delta = c - c_m`` away from the CoM ``c_m`` the model computes from the joint positions.  In the
model's coordinates the LIPM then carries a constant input, ``c_m'' = omega^2 (c_m - p) + omega^2
delta`` (``p`` the CoP): the offset-free form of the MPC's dynamics.  In the coordinates ``c_m +
delta`` the input is gone and the dynamics are the LIPM's (3), those the certificate covers: the
controller plans and stabilizes the CoM ``c_m + delta_hat`` and sends the IK, whose model has no
payload, ``delta_hat`` less.  What the estimate leaves, and how it changes from one sample to the
next, is in the measured one-step errors, which D bounds.

The estimate is the LIPM relation ``delta = p - c_m + c_m'' / omega^2`` averaged over a window of
whole gait cycles: the mean of ``p - c_m`` plus the mean acceleration over ``omega^2``, which is the
change of the model CoM's velocity across the window over its length (the velocity a finite
difference of the joint positions' CoM, not the noisy measured velocity).  What the LIPM leaves out
(the legs' angular momentum, the CoM's height changes) swings with the step: centimetres of CoP along
x at every step for Talos, which a window of whole gait cycles averages out where a low-pass filter
would leave millimetres of them in every sample's estimate.
"""

from __future__ import annotations

from collections import deque

import numpy as np


class ComOffsetObserver:
    """Moving-window estimate [m] of the horizontal offset of the robot's CoM from its model's (module
    docstring), updated once per control period ``period`` [s] from the model CoM and the CoP.

    ``window`` [s] > 0: the window's length, whole gait cycles (of two steps each).  Until the window
    fills, the estimate is over the periods seen (from the first :meth:`update`: standing, ``delta =
    p - c_m``)."""

    def __init__(self, omega: float, period: float, window: float) -> None:
        if not window >= period > 0.0:
            raise ValueError(f"the window must span at least one period ({period} s), got {window} s")
        self.omega2 = omega**2
        self.period = period
        self.length = round(window / period)
        """Periods in the window."""
        # The window's periods and one on each side (the velocities at its ends): model CoM, p - c_m.
        self._coms: deque[np.ndarray] = deque(maxlen=self.length + 2)
        self._residuals: deque[np.ndarray] = deque(maxlen=self.length + 2)
        self._residual_sum = np.zeros(2)  # of every residual held
        self.offset = np.zeros(2)
        """The estimate (2,) [m], world frame."""
        self.applied = np.zeros(2)
        """The estimate the controller applies (2,) [m]: :attr:`offset` as of the last :meth:`latch`
        (zeros before the first)."""

    def update(self, model_com: np.ndarray, cop: np.ndarray) -> np.ndarray:
        """One control period: ``model_com`` (2+,) the model's CoM, ``cop`` (2+,) the CoP of both feet
        [m]; returns the new estimate.

        With ``k`` the periods held (up to the window's and one on each side), the estimate is the
        mean of ``p - c_m`` over the inner ``k - 2`` and their summed second differences of ``c_m``
        (the velocity change between the two ends) over ``T^2 omega^2 (k - 2)``: exact on a LIPM
        trajectory integrated by those second differences.  Until three periods are held it is the
        mean of ``p - c_m`` (standing)."""
        com = np.array(model_com[:2], dtype=float)
        residual = np.asarray(cop[:2], dtype=float) - com
        residuals, coms = self._residuals, self._coms
        if len(residuals) == residuals.maxlen:
            self._residual_sum -= residuals[0]
        residuals.append(residual)
        coms.append(com)
        self._residual_sum = self._residual_sum + residual
        inner = len(coms) - 2
        if inner < 1:
            self.offset = self._residual_sum / len(residuals)
            return self.offset
        mean_residual = (self._residual_sum - residuals[0] - residuals[-1]) / inner
        velocity_change = (coms[-1] - coms[-2]) - (coms[1] - coms[0])
        self.offset = mean_residual + velocity_change / (self.period**2 * self.omega2 * inner)
        return self.offset

    def latch(self) -> None:
        """Apply the estimate as it is now until the next latch."""
        self.applied = self.offset.copy()
