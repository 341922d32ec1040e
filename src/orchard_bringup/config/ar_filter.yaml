# orchard_control ar_filter: AR(k) noise removal of the lateral and heading
# errors (Yule-Walker fit, order chosen by Akaike's FPE; the paper found 4),
# on the estimates sampled at the paper's 10 Hz data output.
enabled: true       # false: pass row_estimate through unchanged
max_order: 10       # highest AR order FPE may choose
sample_period: 0.1  # s, time base of the series the model is fitted on
window_s: 30.0      # s the model is fitted on
refit_period: 1.0   # s between refits
mode: blend         # how the prediction and the measurement are combined
blend_gain: 0.5     # 0..1, weight of the measurement in blend mode
reset_after: 1.0    # s without a valid estimate before the history is dropped
