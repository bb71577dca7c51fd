# leg_pin: the design problem of the hybrid leg (multi-objective optimisation, issue 12).
#
# Units: lengths in metres, angles in degrees (keys end in _deg), forces in newtons, pressures
# in pascals. Every design starts from the packaged parameters (hybrid_leg.yaml) and changes
# only the variables below; the pantograph side l, the stroke range 0.255-0.340 m, the joint
# limits and every mass and inertia stay as they are (bought parts).
#
# variables: name -> [lower, upper] bound; the name is the parameter file's key
# (geometry.<key>, nominal_height_m, or the cylinder's hydraulics.cylinder.bore_m, .rod_m,
# .supply_pa: each design's cylinder is its own parameters' hydraulics.cylinder, which the
# hydraulic margin below uses). The paper's design (in brackets) lies inside every box.
variables:
  geometry.l3_m: [0.100, 0.220]            # |BC|, upper-cylinder base B from C [0.155]
  geometry.theta3_deg: [50.0, 100.0]       # angle of BC [75]
  geometry.l6_m: [0.260, 0.360]            # |OC|, lower-cylinder base C on +X [0.305]
  geometry.l1_m: [0.035, 0.090]            # crank arm |OA| [0.050]
  geometry.l5_m: [0.035, 0.090]            # crank arm |OD| [0.050]
  geometry.gamma_deg: [0.0, 45.0]          # angle DOE of crank ODE [15]
  geometry.gamma_prime_deg: [105.0, 165.0] # angle AOF of crank AOF [135]
  geometry.l7_m: [0.080, 0.220]            # lateral crank |MK| [0.150]
  geometry.l9_m: [0.080, 0.250]            # height of N above the hip axis [0.150]
  geometry.l10_m: [0.200, 0.360]           # lateral offset of N [0.2975]
  geometry.x_m_m: [-0.200, 0.000]          # x of the lateral four-bar plane [-0.100]
  nominal_height_m: [0.700, 0.900]         # stance height [0.80]

# objectives (minimised; 2 to 4 of): peak_force_n (the peak |cylinder force| over the gait set
# below [N]), eta (the mean energy index of the trots below [-]), peak_supply_flow_m3_s (the
# robot's peak quasi-static supply flow over the trots [m^3/s]), mean_hydraulic_power_w (p_s times
# the robot's mean quasi-static supply flow over the trots [W]).
objectives: [peak_force_n, eta]

# peak_force_n: the peak |cylinder force| over the paper's Fig. 5 gait set (coarse sampling).
# Swing 1 s then stance 1 s, stance load 1200 N (the validation case's timing), foot path
# centred on (0, 0, -nominal_height). samples = instants per cycle, both ends included; the
# touchdown instant t = swing_s must fall on the grid.
peak_force_gaits:
  swing_s: 1.0
  stance_s: 1.0
  load_n: 1200.0
  samples: 101
  straight: {lift_m: 0.15, steps_m: [0.1, 0.3, 0.5, 0.7, 0.9]}
  lateral: {lift_m: 0.20, steps_m: [0.05, 0.15, 0.25]}

# eta: the energy index eta (|tau ldot|, eq. 107-108) of the two nominal trots of
# Fig. 6/7 (the points shared by each figure's two sweeps: straight step 0.6 m at lift 0.1 m,
# lateral step 0.1 m at lift 0.05 m), averaged; the supply flow and power objectives take the
# same trots. samples = quadrature nodes per period (x8).
energy_trots:
  period_s: 1.0
  load_n: 1200.0
  samples: 256
  cases:
    - {direction: straight, step_m: 0.60, lift_m: 0.10}
    - {direction: lateral, step_m: 0.10, lift_m: 0.05}

constraints:
  stroke_margin_m: 0.005             # every gait sample (Fig. 5 set and trots) this far inside each stroke end
  min_transmission_angle_deg: 15.0   # every cylinder, over its whole stroke: crank-to-cylinder angle in [15, 165] deg
  workspace_x_extent_m: 1.000        # paper, Fig. 3: about 1000 mm along X ...
  workspace_z_extent_m: 0.450        # ... and 450 mm of height
  workspace_grid: 11                 # stroke-cube samples per cylinder for the extent (coarse: a lower bound)
  min_hydraulic_margin: 0.0          # 1 - |tau| / supply force over the Fig. 5 set and the trots
                                     # with each design's own cylinder (its hydraulics.cylinder)

optimiser:                           # pymoo NSGA-II
  pop_size: 24
