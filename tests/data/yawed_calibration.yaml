# The laser 2.57 m ahead of the antenna, 0.2 m to its right, turned -6 deg.
laser_in_antenna: {x: 2.57, y: -0.20, z: -1.70, yaw_deg: -6.0}
