"""Read named reference configurations (e.g. ``half_sitting``) from an SRDF without Pinocchio."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class ReferencePose:
    """A named SRDF ``group_state``: the free-flyer pose and the joint angles by name.

    Attributes:
        base_xyz: base position (3,).
        base_quat_xyzw: base orientation quaternion in Pinocchio order (x, y, z, w).
        joints: joint name -> angle [rad] for every 1-dof joint listed in the state.
    """

    base_xyz: np.ndarray
    base_quat_xyzw: np.ndarray
    joints: dict[str, float]


def read_group_state(
    srdf: Path | str, name: str = "half_sitting", root_joint: str = "root_joint"
) -> ReferencePose:
    """Parse ``<group_state name=...>`` of ``srdf``.

    Raises:
        KeyError: no group state with that name.
    """
    tree = ET.parse(str(srdf))
    for state in tree.getroot().iter("group_state"):
        if state.get("name") != name:
            continue
        joints: dict[str, float] = {}
        base = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
        for joint in state.iter("joint"):
            values = [float(x) for x in (joint.get("value") or "").split()]
            if joint.get("name") == root_joint:
                base = np.asarray(values, dtype=float)
            elif len(values) == 1:
                joints[str(joint.get("name"))] = values[0]
        return ReferencePose(base_xyz=base[:3].copy(), base_quat_xyzw=base[3:7].copy(), joints=joints)
    raise KeyError(f"group_state {name!r} not in {srdf}")
