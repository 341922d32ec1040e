# Test tractor: only the antenna mount is read by mount_tf_publisher.
tractor: {wheelbase: 2.10}
gps_antenna: {x: 0.30, y: 0.05, z: 2.40}
