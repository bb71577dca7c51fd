# leg_pin: the one source of truth for the hybrid leg's parameters.
#
# Every length in metres, mass in kilograms, inertia in kg m^2, angle in degrees (keys end
# in _deg; converted to radians on load). Symbols are the paper's (see docs/conventions.md).
# "paper" = published in the source paper (section 1.3); "assumed" = not in the paper, fixed
# here as a named default.
#
# Hip frame = the paper's OXYZ: origin O (crank pivot), X forward along OC, Z up, Y left.
geometry:
  l_m: 0.260              # paper: pantograph side |OF| = |OE| = |FG| = ... = l; leg length |OI| = 4 l cos(theta)
  l1_m: 0.050             # paper: crank arm |OA| (upper-cylinder attachment on crank AOF)
  l5_m: 0.050             # paper: crank arm |OD| (lower-cylinder attachment on crank ODE)
  l3_m: 0.155             # paper: frame segment |BC|
  l6_m: 0.305             # paper: frame segment |OC|, along +X
  theta3_deg: 75.0        # paper: angle of BC; B = C + l3 (-cos theta3, 0, sin theta3)
  gamma_deg: 15.0         # paper: angle DOE of crank ODE (alpha = theta5 + gamma)
  gamma_prime_deg: 135.0  # paper: angle AOF of crank AOF (beta = theta1 + gamma')
  l7_m: 0.150             # assumed: lateral crank |MK| on the leg frame (K above M at phi = 0)
  l9_m: 0.150             # assumed: height of the swing-cylinder base N above the hip axis
  l10_m: 0.2975           # assumed: lateral offset of N (N = (x_M, l10, l9)); l8 = 0.2975 m at phi = 0
  x_m_m: -0.100           # assumed: x coordinate of M on the hip axis (the lateral four-bar plane)
limits:
  theta_min_deg: 15.0     # paper: pantograph half-angle theta, lower limit (leg stretched)
  theta_max_deg: 75.0     # paper: upper limit (leg folded)
  phi_min_deg: -15.0      # paper: hip roll phi, lower limit
  phi_max_deg: 15.0       # paper: upper limit
  stroke_min_m: 0.255     # paper: shortest cylinder length l2, l4, l8 (pivot to pivot)
  stroke_max_m: 0.340     # paper: longest cylinder length
# Inertial data (all assumed). Every body is axisymmetric: inertia about its centre of mass
# is diag(i_axial, i_t, i_t) in a frame whose first axis is the body's axis.
inertia:
  barrel:                 # each of the three cylinder barrels (base pivots B, C, N)
    mass_kg: 1.5
    com_m: 0.10           # on the axis, from the base pivot toward the rod end
    i_axial_kg_m2: 0.0005
    i_t_kg_m2: 0.006
  piston_rod:             # each of the three piston rods, piston included (rod ends A, D, K)
    mass_kg: 0.6
    com_m: 0.13           # on the axis, from the rod-end pivot toward the base
    i_axial_kg_m2: 0.00002
    i_t_kg_m2: 0.0035
  crank:                  # crank AOF and crank ODE (each)
    mass_kg: 1.0
    com_m: 0.08           # on OF (resp. OE), from O; inertia axis OF (resp. OE)
    i_axial_kg_m2: 0.0002
    i_t_kg_m2: 0.004
  cross_rod:              # rods FGJ and EGH (each, length 2 l), centre of mass at G
    mass_kg: 1.2
    i_axial_kg_m2: 0.0002
    i_t_kg_m2: 0.02704
  end_rod:                # rods HI and JI (each, length l), centre of mass at the mid-point
    mass_kg: 0.6
    i_axial_kg_m2: 0.0001
    i_t_kg_m2: 0.00338
  foot:                   # foot assembly (foot, guide rod, sleeve, spring), centre of mass at I, axis OI
    mass_kg: 0.8
    i_axial_kg_m2: 0.0004
    i_t_kg_m2: 0.002
  collar:                 # guide collar pivoted at G, centre of mass at G, axis OI
    mass_kg: 0.05
    i_axial_kg_m2: 0.00001
    i_t_kg_m2: 0.00002
  leg_frame:              # leg frame (rolls with phi about the hip axis); inertia in hip axes
    mass_kg: 4.0
    com_xyz_m: [0.15, 0.0, 0.0]
    inertia_diag_kg_m2: [0.03, 0.05, 0.05]
gravity_m_s2: 9.81        # magnitude; gravity acts along -Z
nominal_height_m: 0.80    # assumed: stance foot point is (0, 0, -nominal_height)
# Hydraulic actuator of each of the three cylinders (optional section: a file without it gets
# these values). SI units, pressures gauge (return line at 0 Pa). Every key is a field of
# leg_pin.hydraulics.CylinderSpec / ValveSpec, which check their limits. The cylinders' force
# range (the MJCF forcerange, the URDF effort, the controller's caps) is derived from the cylinder.
hydraulics:
  cylinder:
    bore_m: 0.032                   # assumed: bore (piston diameter), push = p_s pi bore^2 / 4
    rod_m: 0.020                    # assumed: piston-rod diameter, 0 < rod < bore
    supply_pa: 21.0e+6              # assumed: supply pressure (21 MPa), > return_pa
    return_pa: 0.0                  # assumed: return (tank) pressure, >= 0
    dead_volume_cap_m3: 5.0e-6      # assumed: cap chamber volume at the shortest length, > 0
    dead_volume_annulus_m3: 5.0e-6  # assumed: annulus chamber volume at the longest length, > 0
    line_volume_m3: 3.0e-6          # assumed: oil between the valve and each chamber, >= 0
    oil_bulk_modulus_pa: 1.4e+9     # assumed: oil bulk modulus (mineral oil 1.4-1.6 GPa), > 0
    line_bulk_modulus_pa: 5.0e+9    # assumed: effective bulk modulus of the line's wall, > 0
    coulomb_friction_n: 40.0        # assumed: seal friction at speed, >= 0
    viscous_friction_n_s_m: 300.0   # assumed: viscous friction, >= 0
    friction_speed_m_s: 2.0e-3      # assumed: speed over which the Coulomb friction rises, > 0
    piston_leakage_m3_s_pa: 0.0     # assumed: laminar leakage across the piston seal, >= 0
    cavitation_pa: -0.95e+5         # assumed: lowest chamber pressure (vapour pressure, gauge)
    relief_pa: 25.0e+6              # assumed: relief valves' opening pressure, > supply_pa
  valve:
    rated_flow_m3_s: 2.0e-4         # Moog Series 30 catalogue: 12 L/min at full spool, rated drop
    rated_drop_pa: 21.0e+6          # Moog Series 30 catalogue: rated valve drop 210 bar, both lands
    bandwidth_hz: 200.0             # assumed: spool natural frequency (90-degree phase lag)
    damping_ratio: 0.7              # assumed: spool damping ratio, > 0
    leakage_m3_s_pa: 2.0e-13        # assumed: laminar leakage of each metering land, >= 0
    laminar_drop_pa: 1.0e+5         # assumed: drop below which a land's flow is laminar, > 0
