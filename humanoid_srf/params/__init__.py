"""Parameters of the walking MPC and of the robots: the types, the robot specs, the presets and the
TOML input and output.

* :mod:`~humanoid_srf.params.types` -- regions, robot geometry, MPC settings, the configuration;
* :mod:`~humanoid_srf.params.gains` -- a robot's tuning (servos, IK, stabilizer, fall limits);
* :mod:`~humanoid_srf.params.spec` -- the robot spec, one per robot (``models/<robot>/robot.toml``);
* :mod:`~humanoid_srf.params.presets` -- the named configurations;
* :mod:`~humanoid_srf.params.tables` -- TOML tables read into dataclasses, the schema derived from
  their fields;
* :mod:`~humanoid_srf.params.toml_io` -- the configuration file, read and written.

Every name is re-exported here (``from humanoid_srf.params import talos``).
"""

from __future__ import annotations

from humanoid_srf.params.gains import ActuatorGains, FallLimits, IKWeights, StabilizerGains
from humanoid_srf.params.presets import (
    PRESETS,
    TALOS_DISTURBANCE,
    g1,
    hrp2,
    preset,
    talos,
    talos_hexagonal,
    talos_nominal,
)
from humanoid_srf.params.spec import (
    COM_HEIGHT_TOLERANCE,
    RobotSpec,
    builtin_spec,
    check_walkable,
    load_spec,
    resolve_spec,
    spec_names,
)
from humanoid_srf.params.tables import schema
from humanoid_srf.params.toml_io import (
    LoadedConfig,
    config_from_dict,
    load_config,
    read_config,
    read_config_dict,
    save_config,
    to_toml,
    written_tables,
)
from humanoid_srf.params.types import (
    CONSTRAINT_SAMPLES,
    GRAVITY,
    MAX_CONFIG_BYTES,
    MAX_HORIZON,
    MAX_NAME_LENGTH,
    MAX_POLYGON_EDGES,
    MAX_SAMPLES_PER_STEP,
    TERMINAL_CONSTRAINTS,
    YAW_INWARD_LIMIT,
    YAW_LEVELS,
    ConfigError,
    CostWeights,
    MPCParameters,
    Polygon,
    RobotGeometry,
    WalkingConfig,
    YawParameters,
)

__all__ = [
    "COM_HEIGHT_TOLERANCE",
    "CONSTRAINT_SAMPLES",
    "GRAVITY",
    "MAX_CONFIG_BYTES",
    "MAX_HORIZON",
    "MAX_NAME_LENGTH",
    "MAX_POLYGON_EDGES",
    "MAX_SAMPLES_PER_STEP",
    "PRESETS",
    "TALOS_DISTURBANCE",
    "TERMINAL_CONSTRAINTS",
    "YAW_INWARD_LIMIT",
    "YAW_LEVELS",
    "ActuatorGains",
    "ConfigError",
    "CostWeights",
    "FallLimits",
    "IKWeights",
    "LoadedConfig",
    "MPCParameters",
    "Polygon",
    "RobotGeometry",
    "RobotSpec",
    "StabilizerGains",
    "WalkingConfig",
    "YawParameters",
    "builtin_spec",
    "check_walkable",
    "config_from_dict",
    "g1",
    "hrp2",
    "load_config",
    "load_spec",
    "preset",
    "read_config",
    "read_config_dict",
    "resolve_spec",
    "save_config",
    "schema",
    "spec_names",
    "talos",
    "talos_hexagonal",
    "talos_nominal",
    "to_toml",
    "written_tables",
]
