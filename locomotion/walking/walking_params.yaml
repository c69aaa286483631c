# Tunables shared by the ground modes (locomotion/walking/): when a walking robot has fallen.
walking:
  fall:
    max_tilt: 1.1          # [rad] the trunk's long axis this far from vertical is a fall
    min_contact_force: 5.0 # [N] a link that is no end effector's contact link, on the ground this hard
    min_ground_normal: 0.5 # a contact is the ground when its normal is within 60 deg of vertical
                           #   (a wall's is horizontal: an arm brushing a gate's wall end is no fall)
