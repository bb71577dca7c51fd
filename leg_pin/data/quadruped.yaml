# leg_pin: parameters of the whole quadruped (the legs take leg_pin/data/hybrid_leg.yaml).
# SI units. Trunk frame: X forward, Y left, Z up, origin at the trunk's centre.
trunk:
  size_m: [1.2, 0.5, 0.25]     # box length (X), width (Y), height (Z)
  robot_weight_n: 2400.0       # total weight of robot + payload, m g (2 stance legs x 1200 N); sets the trunk mass
hips:                          # hip frames (origin O of each leg) at (+-x, +-y, z) in the trunk frame
  x_m: 0.50                    # front legs at +x, hind legs at -x
  y_m: 0.25                    # left legs at +y, right legs (mirrored in the XZ plane) at -y
  z_m: 0.0
