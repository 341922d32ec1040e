# orchard_control ar_filter: AR(k) noise removal of the lateral and heading
# errors (Yule-Walker fit, order chosen by Akaike's FPE; the paper found 4).
enabled: true      # false: pass row_estimate through unchanged
max_order: 10      # highest AR order FPE may choose
window: 300        # samples the model is fitted on
refit_every: 10    # samples between refits
mode: blend        # how the prediction and the measurement are combined
blend_gain: 0.5    # 0..1, weight of the measurement in blend mode
reset_after: 1.0   # s without a valid estimate before the history is dropped
