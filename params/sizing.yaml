# Stage sizing (thesis chapter 5, appendix E.1-E.3). SI units; fields ending in _deg are degrees,
# _g grams. Defaults not written here come from nausicaa/design/params.py (the same thesis tables).

bounds:                      # Table E.1
  alpha_deg: {lower: -4.0, upper: 8.0}
  aileron_deg: {lower: -30.0, upper: 30.0}
  elevator_deg: {lower: -30.0, upper: 30.0}
  rudder_deg: {lower: -30.0, upper: 30.0}
  span_projected_m: {lower: 0.30, upper: 0.75}
  chord_m: {lower: 0.10, upper: 0.30}
  tail_arm_m: {lower: 0.40, upper: 0.80}
  htail_span_m: {lower: 0.20, upper: 0.50}
  vtail_height_m: {lower: 0.10, upper: 0.30}
  boom_length_m: {lower: 0.35, upper: 0.70}

mission:                     # Table E.7
  speed_mps: 6.5
  turn_speed_mps: 4.0
  bank_deg: 50.0
  bank_entry_s: 0.20
  arena_length_m: 8.40
  arena_width_m: 4.80
  arena_height_m: 3.50
  wall_clearance_m: 0.20
  altitude_m: 0.0            # ISA sea level: rho 1.225 kg/m3, nu 1.46e-5 m2/s (Re_c 7.33e4 at c = 0.1646 m)

planform:                    # Tables E.7-E.8
  airfoil: naca0002
  dihedral_deg: 10.0
  htail_aspect_ratio: 4.0
  vtail_aspect_ratio: 2.0
  wing_sections: 7
  tail_sections: 5
  aileron_span_fraction: {lower: 0.30, upper: 0.85}
  aileron_chord_fraction: 0.30
  elevator_chord_fraction: 0.30
  rudder_chord_fraction: 0.35
  nose_station_m: -0.10
  boom_radius_m: 0.002
  wing_root_height_m: 0.026  # spar station above the boom, Table E.25

materials:                   # Tables E.9 and E.17
  wing_foam: {density_kgm3: 33.0, thickness_m: 0.006, modulus_Pa: 1.5e6}
  tail_foam: {density_kgm3: 40.0, thickness_m: 0.003, modulus_Pa: 1.0e6}
  wing_spar: {outer_diameter_m: 0.004, inner_diameter_m: 0.003, density_kgm3: 1400.0, modulus_Pa: 25.0e9}
  boom: {outer_diameter_m: 0.004, inner_diameter_m: 0.002, density_kgm3: 1400.0, modulus_Pa: 25.0e9}
  tape: {width_m: 0.010, thickness_m: 0.00013, areal_density_kgm2: 0.175, modulus_Pa: 10.0e9}
  glue_fraction: 0.08

onboard:                     # Table E.10; items default to nausicaa/design/params.py (_default_items)
  deflection_limit_deg: 30.0
  servo_rate_dps: 400.0
  servo_torque_Nm: 0.009
  # The thesis publishes no stations for its sizing-model items, only the CG they give: x_CG = 0.1137 m
  # for the Table 5.1 geometry (Table E.11). Our items sit at the manufactured glider's stations
  # (Tables E.23-E.24); this shift of the body-mounted ones reproduces that CG (0.1196 m unshifted).
  body_station_shift_m: -0.0127

limits:                      # Table E.2 and eq. (5.3)
  pitch_moment_tolerance: 1.0e-6
  lift_coefficient_max: 1.2
  glide_ratio_min: 6.0
  reynolds_min: 2.0e4
  wing_loading_Nm2: {lower: 2.0, upper: 20.0}
  static_margin: {lower: 0.05, upper: 0.10}
  htail_volume: {lower: 0.50, upper: 1.00}
  vtail_volume: {lower: 0.03, upper: 0.08}
  roll_damping_min: 1.0e-4
  deflection_allowance: 0.08
  softplus_sharpness_per_m: 25.0   # reproduces the Table E.14 deflection terms from the E.16 ratios

objective:                   # Table E.3
  sink_scale_mps: 1.0
  sink: 1.0
  mass_scale_kg: 0.10
  mass: 0.04699
  trim_scale_deg: 10.0
  trim: 0.01326
  trim_rudder_factor: 0.30
  trim_aileron_factor: 0.15
  wing_deflection: 2.152
  htail_deflection: 0.07831
  roll_time_scale_s: 0.45
  roll_time: 0.2471

solver:                      # Table E.4
  max_iterations: 1000
  hessian: limited-memory
  n_starts: 30
  seed: 20
  n_keep: 10
  duplicate_tolerance_m: [0.010, 0.005, 0.010]
  active_set_tolerance: 1.0e-3
  constraint_tolerance: 1.0e-5
  workers: 2                 # not in the thesis: processes for the solves and audits; results do not depend on it

robustness:                  # Tables E.5-E.6, Algorithm E.2
  n_scenarios: 100
  seed: 30
  families: {mild: 25, harsh: 25, gust: 25, compound: 25, mild_fraction: 0.5}
  tail_fraction: 0.20
  feasible_fraction_tie: 0.0
  tail_sink_tie_mps: 0.005
  static_margin_min: 0.0
  alpha_limits_deg: {lower: -4.0, upper: 8.0}
  rate_utilisation: 0.80
  perturbations:
    mass_scale: {lower: 1.00, upper: 1.10}
    cg_shift_mac: {lower: -0.06, upper: 0.06}
    incidence_deg: {lower: -2.0, upper: 2.0}
    control_effectiveness: {lower: 0.85, upper: 1.00}
    control_bias_deg: {lower: -3.0, upper: 3.0}
    inertia_scale: {lower: 0.90, upper: 1.10}
    stiffness_scale: {lower: 0.80, upper: 1.30}
    gust_mps: {lower: -0.30, upper: 0.30}
    turn_gust_mps: {lower: -0.20, upper: 0.20}
    drag_scale: {lower: 1.00, upper: 1.25}

sensitivity:                 # Algorithm E.3
  relative_steps: [0.04, 0.02, 0.01, 0.005, 0.0025]
  relative_noise: 1.0e-9
  output_floor: 1.0e-6

# Not in the thesis: J along one geometry variable with the others re-optimised (IPOPT, variable pinned),
# through the thesis' value of it. Chord is the one geometry variable no bound or active constraint holds
# at the optimum (b_y and l_t sit on bounds; SM and V_V fix b_H and h_V), so the profile shows how sharply
# the objective fixes it. Profiled designs within near_optimal of J* are candidates of the robust
# selection beside the multistart's: the objective cannot tell them apart, so robustness decides.
# step_m is just above the 0.005 m chord tolerance of Table E.4, so each is a distinct geometry.
profile:
  variable: chord_m
  step_m: 0.006
  steps: 3
  near_optimal: 1.0e-3
  candidates: true

profiles:
  smoke:                     # one start, four scenarios, a two-step ladder, no profile: the whole stage in under a minute
    solver: {n_starts: 1, n_keep: 1}
    robustness:
      n_scenarios: 4
      families: {mild: 1, harsh: 1, gust: 1, compound: 1}
    sensitivity: {relative_steps: [0.02, 0.01]}
    profile: {steps: 0}      # the profile's three pinned solves would take ~12 s of the minute
