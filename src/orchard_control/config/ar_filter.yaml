# ar_filter parameters (private, ~name). Samples are row estimates (10 Hz).
window: 300        # samples in the sliding fit window (30 s at 10 Hz)
max_order: 10      # highest AR order tried by Akaike's FPE
refit_every: 10    # samples between refits (1 s at 10 Hz)
enabled: true      # false: pass estimates through unchanged
mode: blend        # predict (the paper) | forecast | blend; see README
blend_gain: 0.5    # share of the innovation kept in blend mode, 0..1
reset_after: 1.0   # s; a longer gap between valid estimates restarts the history
