"""Colours (RGBA, 0-255), point radii and line widths [m] of everything the recorder draws, shared by
the 3-D scene, the top view and the plots so that one quantity has one colour everywhere."""

from __future__ import annotations

Color = tuple[int, int, int, int]

COLORS: dict[str, Color] = {
    "com": (230, 60, 40, 255),
    "com_reference": (240, 170, 30, 255),
    "cop": (40, 110, 230, 255),
    "capture_point": (170, 60, 200, 255),
    "dcm_reference": (215, 160, 235, 255),
    "zmp_reference": (140, 200, 255, 255),
    "zmp_desired": (0, 190, 170, 255),
    "feet": (40, 40, 40, 255),
    "measured_feet": (120, 120, 125, 255),
    "support_polygon": (30, 160, 80, 255),
    "support_foot": (30, 160, 80, 255),
    "footstep": (240, 140, 20, 255),
    "plan_com": (230, 60, 40, 255),
    "plan_cop": (40, 110, 230, 255),
    "push": (255, 40, 130, 255),
    "floor": (200, 200, 205, 255),
    "grid": (175, 175, 180, 255),
    "floor_grid": (120, 120, 125, 255),
    "reference": (150, 150, 150, 255),
}

#: Point radii [m] (3-D and top view).
RADII: dict[str, float] = {
    "com": 0.025,
    "com_reference": 0.02,
    "cop": 0.02,
    "capture_point": 0.02,
    "dcm_reference": 0.014,
    "zmp_reference": 0.014,
    "zmp_desired": 0.016,
    "feet": 0.012,
}

LINE_RADIUS = 0.004
#: Measured soles in the top view: a wide band under the thinner plan and polygon lines.
WIDE_LINE_RADIUS = 0.009
THIN_LINE_RADIUS = 0.0025
ARROW_RADIUS = 0.015

#: Length of a push arrow per newton of force [m/N]: 300 N (a 30 N s push over 0.1 s) draws 0.9 m.
PUSH_ARROW_M_PER_N = 0.003
#: In 3-D the push arrow points at the pelvis and stops this far from it [m], outside the robot's
#: meshes (an arrow ending at the pelvis is hidden inside the body).
PUSH_ARROW_STANDOFF_M = 0.25
