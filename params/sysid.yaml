# Stage `sysid`: residual calibration from launch records (thesis 6.2.3, App. F.1.2-F.1.3).
#
# Algorithm F.1 on the neutral launches, then Algorithm F.2 on the pulse launches. The parameter
# family is eq. 6.17 (nausicaa/sysid/parameters.py: thesis_parameters); the prior is the plant the
# airframe stage builds with the Table F.9-F.12 residuals. Held-out seed 606 as in Table F.7.
calibration:
  heldout_fraction: 0.4
  seed: 606
  longitudinal_stages:
    - [Cm_att]
    - [Cm_att, fuselage_drag_area]
    - [Cm_att, Cm_tr, fuselage_drag_area]
  lateral_candidates:
    - [Cl_beta_attached, Cn_beta_attached]
    - [Cl_p_hat_attached, Cn_r_hat_attached]
    - [Cl_bias_attached, Cn_bias_attached]
    - [Cl_beta_attached, Cn_beta_attached, Cl_p_hat_attached, Cn_r_hat_attached]
    - [CY_beta_attached, Cl_beta_attached, Cn_beta_attached, Cl_bias_attached, Cn_bias_attached]
  acceptance_tolerance: 0.02
  pareto_tolerance: 0.05
  max_evaluations: 30
  # Q_y of eq. 6.18 as error scales: 0.1 m of position or 0.1 rad of attitude costs 1.
  weights: {position_m: 0.1, angle_rad: 0.1}

profiles:
  smoke:
    calibration:
      max_evaluations: 8
      lateral_candidates:
        - [Cl_beta_attached, Cn_beta_attached]
