"""The layout a recording opens on (Rerun blueprint).

::

    +----------------------------------+----------------------------------+
    | 3-D "Walk": the eye follows the  | DCM x   (reference, measured)    |
    | robot (it tracks                 | DCM y                            |
    | world/follow_target)             | ZMP x   (reference, desired,     |
    |                                  |          measured, CoP bounds)   |
    +----------------------------------+ ZMP y                            |
    | 2-D "Top view": footsteps, soles,+----------------------------------+
    | support polygon, CoP / ZMP, CoM, | tabs: velocity, CoP and bounds,  |
    | DCM, pushes, around the robot    |       computation, certificate   |
    +----------------------------------+----------------------------------+

The DCM and ZMP plots show a window from 4 s before to 1 s after the time cursor (the steps stay
readable on a long walk; it scrolls while playing); velocity, CoP bounds and timings show the whole
walk.  The blueprint, selection and time panels start collapsed (more room for the views; the
collapsed time panel keeps the play controls and the time slider).
"""

from __future__ import annotations

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from humanoid_srf.recording.columns import TIMELINE
from humanoid_srf.recording.scene3d import FOLLOW_ENTITY, FOLLOW_HALF_EXTENT
from humanoid_srf.recording.topdown import ORIGIN, VISUAL_X_RANGE, VISUAL_Y_RANGE
from humanoid_srf.records import SceneConfig

#: Direction from the robot to the eye: a three-quarter view from the front right, a little above
#: (forward and sideways pushes both show as arrows, neither end-on).
EYE_DIRECTION = np.array([2.2, -2.4, 1.2])
#: Where the eye looks before it has the tracked box to follow: a walk starts near the origin [m].
EYE_START_TARGET = np.array([0.0, 0.0, 0.85])

#: The window of the DCM and ZMP plots around the time cursor [s].
DETAIL_WINDOW_S = (-4.0, 1.0)
#: Spacing of the 3-D floor grid [m], drawn this far above the floor (above the floor box) [m].
GRID_SPACING = 0.5
GRID_LIFT = 0.002
GRID_COLOR = (110, 110, 115, 255)

VIEW_3D = "Walk (camera follows the robot)"
VIEW_TOP = "Top view (follows the robot)"


def eye_controls() -> rrb.EyeControls3D:
    """An orbital eye tracking :data:`FOLLOW_ENTITY`, placed as Rerun places it when tracking starts."""
    distance = 1.5 * float(np.linalg.norm(FOLLOW_HALF_EXTENT))
    position = EYE_START_TARGET + distance * EYE_DIRECTION / np.linalg.norm(EYE_DIRECTION)
    return rrb.EyeControls3D(
        kind=rrb.Eye3DKind.Orbital,
        position=position,
        look_target=EYE_START_TARGET,
        eye_up=[0.0, 0.0, 1.0],
        tracking_entity=FOLLOW_ENTITY,
    )


def walk_view(floor_z: float = 0.0) -> rrb.Spatial3DView:
    """The 3-D scene, seen by an eye that follows the robot, over a floor grid (it shows the motion)."""
    grid = rrb.LineGrid3D(
        visible=True,
        spacing=GRID_SPACING,
        plane=rr.components.Plane3D([0.0, 0.0, 1.0], floor_z + GRID_LIFT),
        color=GRID_COLOR,
    )
    return rrb.Spatial3DView(origin="world", name=VIEW_3D, eye_controls=eye_controls(), line_grid=grid)


def top_view() -> rrb.Spatial2DView:
    """The top view, framed around the smoothed CoM."""
    return rrb.Spatial2DView(
        origin=ORIGIN,
        name=VIEW_TOP,
        visual_bounds=rrb.VisualBounds2D(x_range=VISUAL_X_RANGE, y_range=VISUAL_Y_RANGE),
    )


def detail_view(origin: str, name: str, contents: list[str] | None = None) -> rrb.TimeSeriesView:
    """A time series over :data:`DETAIL_WINDOW_S` around the cursor, legend top left."""
    window = rrb.VisibleTimeRange(
        TIMELINE,
        start=rrb.TimeRangeBoundary.cursor_relative(seconds=DETAIL_WINDOW_S[0]),
        end=rrb.TimeRangeBoundary.cursor_relative(seconds=DETAIL_WINDOW_S[1]),
    )
    return rrb.TimeSeriesView(
        origin=origin,
        name=name,
        contents=contents or ["$origin/**"],
        time_ranges=[window],
        plot_legend=rrb.PlotLegend(rrb.Corner2D.LeftTop),
    )


def zmp_view(axis: str) -> rrb.TimeSeriesView:
    """ZMP reference / desired / measured on one axis, with the bounds of the support polygon."""
    contents = [f"plots/zmp/{axis}/**", f"plots/cop/{axis}_min", f"plots/cop/{axis}_max"]
    return detail_view(f"plots/zmp/{axis}", f"ZMP {axis} [m]", contents)


def default_blueprint(scene: SceneConfig | None = None) -> rrb.Blueprint:
    """The layout the file opens on (module docstring); ``scene`` places the floor grid."""
    floor_z = 0.0 if scene is None else scene.floor_z
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(walk_view(floor_z), top_view(), row_shares=[3, 2]),
            rrb.Vertical(
                detail_view("plots/dcm/x", "DCM x [m]"),
                detail_view("plots/dcm/y", "DCM y [m]"),
                zmp_view("x"),
                zmp_view("y"),
                rrb.Tabs(
                    rrb.TimeSeriesView(origin="plots/velocity", name="Velocity [m/s]"),
                    rrb.TimeSeriesView(origin="plots/cop", name="CoP and bounds [m]"),
                    rrb.TimeSeriesView(origin="plots/timing", name="Computation [ms]"),
                    rrb.TextDocumentView(origin="certificate", name="Certificate"),
                ),
                row_shares=[1, 1, 1, 1, 1],
            ),
            column_shares=[3, 2],
        ),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(state="collapsed", timeline=TIMELINE),
    )
