# ar_filter parameters (private, ~name). The model runs on the estimate
# series sampled every sample_period seconds (the paper's 10 Hz data output),
# whatever rate the estimates come at (75 Hz at 500000 baud); every estimate
# still gets an output.
sample_period: 0.1  # s, time base of the series the model is fitted on
window_s: 30.0     # s of samples in the sliding fit window (300 at 10 Hz)
refit_period: 1.0  # s between refits
max_order: 10      # highest AR order tried by Akaike's FPE
enabled: true      # false: pass estimates through unchanged
mode: blend        # predict (the paper) | forecast | blend; see README
blend_gain: 0.5    # share of the innovation kept in blend mode, 0..1
reset_after: 1.0   # s; a longer gap between valid estimates restarts the history
