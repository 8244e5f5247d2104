"""Walking a humanoid (a robot spec) in MuJoCo under the certified MPC.

:func:`humanoid_srf.walking.loop.walk` is the one-call entry point and
:func:`humanoid_srf.walking.gate.certified_walk` the gated one (certify, then walk).  The loop's
components, one module each: ``plant`` (the robot in MuJoCo), ``estimator`` (measurements), ``planner_step``
(gait, projection onto X, MPC), ``tracker`` (IK targets), ``supervisor`` (command, phases, falls),
``metrics`` (summary), ``telemetry`` (records), wired per tick by ``controller``.

This ``__init__`` imports nothing, so that ``humanoid_srf.walking.geometry`` stays light.
"""
