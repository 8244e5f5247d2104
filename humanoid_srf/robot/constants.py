"""Talos numbers the walking stack needs (no heavy imports).

The sole size and the walking CoM height are typed once, in :mod:`humanoid_srf.params`
(``TALOS_SOLE_LENGTH``, ``TALOS_SOLE_WIDTH``, ``TALOS_COM_HEIGHT``, used by the ``talos`` preset); the
MJCF sole box and the robot layer derive theirs from them here, so the MPC's support polygon P is the
box MuJoCo simulates.
"""

from __future__ import annotations

from humanoid_srf.params import TALOS_COM_HEIGHT, TALOS_SOLE_LENGTH, TALOS_SOLE_WIDTH

# Foot outline from the bounding box of ankle_X_collision.stl in the leg_*_6_link frame:
# x in [-0.11628, 0.10455], y in [-0.0672, 0.0672], bottom z = -0.10740 (sole frame is at z = -0.107).
SOLE_HALF_LENGTH = TALOS_SOLE_LENGTH / 2
"""Half length of the sole collision box [m] (0.1104; sole length 0.2208 m)."""
SOLE_HALF_WIDTH = TALOS_SOLE_WIDTH / 2
"""Half width of the sole collision box [m] (0.0672; sole width 0.1344 m)."""
SOLE_HALF_THICKNESS = 0.005
SOLE_CENTER_X = -0.0059
"""Box centre along the sole frame x axis [m] (the foot reaches further back than forward)."""
SOLE_LENGTH = TALOS_SOLE_LENGTH
SOLE_WIDTH = TALOS_SOLE_WIDTH

WALKING_COM_HEIGHT = TALOS_COM_HEIGHT
"""Recommended constant LIPM CoM height for Talos walking [m] (measurements in models/README.md)."""
