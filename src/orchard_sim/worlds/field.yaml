# A paper-like field (Barawid et al. 2007, sec. 4.1): the 40 m x 3 m lane of
# young trees with gaps of worlds/default.yaml, on real ground and seen by a
# real sensor. The tractor (suspension, side slip, steering play) is
# orchard_bringup's config/tractor.yaml; the LMS sits 0.70 m up at the front
# (calibration.yaml), in the 80 m mode (+-5 cm) at 1 deg. Why each number:
#
# - The ground: a campus plot "resembling an orchard" is grass on soil, near
#   level but laid to fall for drainage: 0.5 deg along the rows, 1.5 deg
#   across (2.6 %). Turf over wheel ruts and clods is rough by a couple of
#   centimetres over about a metre: 2 cm RMS, bumps 0.6-2.4 m apart (the
#   tyres bridge shorter ones). Under a 2.1 m wheelbase and a 1.4 m track
#   that tilts the chassis by about 0.5-1 deg RMS, quasi-static at
#   0.36 m/s and nearer the 2 Hz resonance at 1.43 m/s.
# - The trees: young (a few years) trees on a 1 m spacing: 10 cm trunks
#   (radius 0.05) with the central leader up through the crown (2.4 m);
#   small crowns of 0.35 m radius starting at 0.8 m, just above the scan
#   plane: a level plane passes under them and sees the trunks, a plane
#   tilted up by a degree meets the crowns from 6 m on. Young, open crowns
#   let about a third of the beams through (foliage_porosity 0.3).
# - Weeds: tufts 2-5 cm across, 0.4 m tall, about one per 20 m^2: under the
#   plane unless it pitches down (1 deg: met 17 m ahead).
# - The sensor: range noise 2.5 cm (1 sigma: the paper's +-5 cm of the 80 m
#   mode at 2 sigma; SICK states about 1 cm statistical error on good
#   targets, bark and leaves are worse), 0.5 % of beams invalid outdoors (sunlight, weak returns off wet bark:
#   NaN, as the driver reads the LMS's error codes), a beam 0.7 deg wide
#   (about 12 mrad, the order SICK states for its scanners' spots) mixing
#   edges with what is behind, each beam taken at its own time in the
#   mirror's sweep.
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
  slope_deg: {along: 0.5, across: 1.5}
  roughness: {amplitude_m: 0.02, wavelength_m: 1.2}
start_pose: [-6.0, 0.3, 4.0]   # 6 m of approach before the first trees
goal_along_lane: 40.0
specified_segment: [4.0, 14.0]   # no gaps in either row
scanner: {noise_std: 0.025, resolution_deg: 1.0, range_mode: 80m, dropout_prob: 0.005,
          foliage_porosity: 0.3, beam_width_deg: 0.7, beam_timing: sweep}
seed: 7
