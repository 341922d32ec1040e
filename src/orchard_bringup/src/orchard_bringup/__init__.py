"""orchard_bringup: the orchard simulator and the speed-trial runner."""
