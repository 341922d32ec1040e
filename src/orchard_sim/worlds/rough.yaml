# worlds/field.yaml on rough, sloping ground (a headland track, an old
# orchard's rutted alleys): 5 cm RMS roughness with bumps 0.5-2 m apart, a
# 2 deg rise along the rows and a 4 deg cross slope. The chassis tilts by
# 2-3 deg RMS, the scan plane meets the ground ahead within 10-20 m, and the
# tractor side-slips downhill: the world for comparing the detector with and
# without the IMU's roll and pitch. Trees, weeds and sensor as in field.yaml.
rows:
  - start: [0.0, 1.5]        # left row
    end: [48.0, 1.5]
    tree_spacing: 1.0
    trunk_radius: 0.05
    trunk_height: 2.4
    canopy_radius: 0.35
    canopy_bottom: 0.8
    canopy_top: 2.4
    position_jitter: 0.03
    missing: [[14.5, 17.5], [32.5, 35.5]]
  - start: [0.0, -1.5]       # right row
    end: [48.0, -1.5]
    tree_spacing: 1.0
    trunk_radius: 0.05
    trunk_height: 2.4
    canopy_radius: 0.35
    canopy_bottom: 0.8
    canopy_top: 2.4
    position_jitter: 0.03
    missing: [[23.5, 26.5]]
clutter: {density_per_m2: 0.05, radius: 0.02, radius_max: 0.05, height: 0.4}
terrain:
  slope_deg: {along: 2.0, across: 4.0}
  roughness: {amplitude_m: 0.05, wavelength_m: 1.0}
start_pose: [-6.0, 0.3, 4.0]
goal_along_lane: 40.0
specified_segment: [4.0, 14.0]
scanner: {noise_std: 0.025, resolution_deg: 1.0, range_mode: 80m, dropout_prob: 0.005,
          foliage_porosity: 0.3, beam_width_deg: 0.7, beam_timing: sweep}
seed: 7
