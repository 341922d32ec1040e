# The paper's mount (Barawid et al. 2007), as calibrate_lms writes it.
laser_in_antenna: {x: 2.57, y: -0.056, z: -1.70, yaw_deg: 2.8}
