"""orchard_perception Python tools: scanner mounting calibration and sensor mounts."""
