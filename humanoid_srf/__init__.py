"""Certified humanoid walking: LIPM MPC, strong-recursive-feasibility certificate, Talos in MuJoCo."""

__version__ = "0.1.0"
