"""Talos numbers the walking stack needs (no heavy imports)."""

from __future__ import annotations

# Foot outline from the bounding box of ankle_X_collision.stl in the leg_*_6_link frame:
# x in [-0.11628, 0.10455], y in [-0.0672, 0.0672], bottom z = -0.10740 (sole frame is at z = -0.107).
SOLE_HALF_LENGTH = 0.1104
"""Half length of the sole collision box [m] (sole length 0.2208 m)."""
SOLE_HALF_WIDTH = 0.0672
"""Half width of the sole collision box [m] (sole width 0.1344 m)."""
SOLE_HALF_THICKNESS = 0.005
SOLE_CENTER_X = -0.0059
"""Box centre along the sole frame x axis [m] (the foot reaches further back than forward)."""
SOLE_LENGTH = 2 * SOLE_HALF_LENGTH
SOLE_WIDTH = 2 * SOLE_HALF_WIDTH

WALKING_COM_HEIGHT = 0.85
"""Recommended constant LIPM CoM height for Talos walking [m] (measurements in models/README.md)."""
