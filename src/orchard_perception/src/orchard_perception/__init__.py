"""orchard_perception Python tools: the scanner mounting calibration."""
