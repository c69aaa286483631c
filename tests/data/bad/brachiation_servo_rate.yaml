# A reach servo faster than the joints' velocity limits (max_rate is a fraction of them, at most 1).
overhand:
  reach_servo: {max_rate: 2.0}
