# diagnostic_aggregator: groups /diagnostics into diagnostics_agg (stack.launch
# loads it with subst_value: diag_ns is "" or the stack's namespace and a slash,
# so that each stack's aggregator takes only the statuses of its own nodes,
# "ns/node: task"; regex is a full match, hence the leading and trailing .*).
pub_rate: 1.0
analyzers:
  scanner:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Scanner
    regex: ['$(arg diag_ns).*(lms|sick).*']
  perception:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Perception
    regex: ['$(arg diag_ns).*(row_detector|mount_tf).*']
  control:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Control
    regex: ['$(arg diag_ns).*(ar_filter|row_controller).*']
  simulation:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Simulation
    regex: ['$(arg diag_ns).*(orchard_sim|lms2xx_emulator).*']
