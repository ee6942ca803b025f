# Per-sensor bookkeeping of an estimator: what was fused, what was rejected and why.
string sensor                   # e.g. "gps", "compass", "imu", "gyro", "thrusters"
uint64 accepted                 # measurements fused
uint64 rejected_invalid         # NaN/Inf, absurd values, bad covariance, no fix
uint64 rejected_out_of_order    # older than the reorder buffer, duplicate stamps, time jumps
uint64 rejected_gate            # failed the Mahalanobis (chi-squared) gate
float64[] last_innovation       # innovation of the last fused measurement [sensor units]
float64 last_nis                # its normalized innovation squared [-]
