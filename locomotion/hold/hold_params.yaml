# Tunables of the hold mode (locomotion/hold/hold_posture.hpp). Times [s].
hold:
  ramp_time: 0.5   # from the handed-over posture to the held one (smooth, zero end rates)
