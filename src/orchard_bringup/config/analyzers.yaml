# diagnostic_aggregator: groups /diagnostics into /diagnostics_agg.
pub_rate: 1.0
analyzers:
  scanner:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Scanner
    contains: ['lms', 'sick']
  perception:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Perception
    contains: ['row_detector', 'mount_tf']
  control:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Control
    contains: ['ar_filter', 'row_controller']
  simulation:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Simulation
    contains: ['orchard_sim', 'lms2xx_emulator']
