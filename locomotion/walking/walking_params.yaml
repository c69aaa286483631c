# Tunables shared by the ground modes (locomotion/walking/): when a walking robot has fallen.
walking:
  fall:
    max_tilt: 1.1          # [rad] the trunk's long axis this far from vertical is a fall
    min_contact_force: 5.0 # [N] a link that is no end effector's contact link, on the ground this hard
