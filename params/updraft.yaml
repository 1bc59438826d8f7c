# Stage `updraft`: the fluctuation field and the four updraft surrogates (thesis ch. 4, App. D).
#
# Every choice the thesis reports is a point of this search space, not a constant:
#   soft-L1 loss; single fan f_scale 1.5 and gamma = (0.05, 0.20, 0.70, 1.5, 2); four fans f_scale 1.5
#   for the left pair (x = 3.0 m: fans 0 and 2) and 1.0 for the right pair (x = 5.4 m: fans 1 and 3),
#   gamma = (0.03, 0.10, 0.80, 1.5, 2); Matern 3/2 (single) and Matern 5/2 (four); alpha_scale 1.2
#   (single) and 1.0 (four). tests/updraft/test_params.py checks that they stay inside.
seed: 0
workers: 2

# Parametric models (plume, annular, harmonic): every loss x f_scale per fan group x gamma is fitted
# on every plane from search_starts starts; the lowest SAE/SAE_best + WRMSE/WRMSE_best is selected
# and refitted from n_starts starts.
search:
  losses: [soft_l1, huber, cauchy]
  f_scales: [1.0, 1.5]
  fan_groups:
    four: [[0, 2], [1, 3]]
  # gamma = (lambda_ridge, lambda_cap, kappa, eta, N) of eq. 4.13 (harmonic model only)
  gammas:
    - [0.05, 0.20, 0.70, 1.5, 2]
    - [0.03, 0.10, 0.80, 1.5, 2]
  search_starts: 2
  n_starts: 8

# Residual GP: input set, kernel and alpha_scale by grouped cross-validation (3 planes held out per
# fold, validation WRMSE), then the marginal likelihood from n_starts starts. Candidates within one
# standard error of the best held-out WRMSE (paired over held-out planes) tie, and the tie goes to
# the one that fits its training planes best. Inputs: "polar" is eq. 4.15; "polar_fan" adds the
# nearest fan's centre, so that a multi-fan layout's fans are not aliased onto one polar pattern
# (single-fan layouts try "polar" only). alpha_i is applied to the standardised residual, as the
# thesis' figures require (see nausicaa/updraft/gp.py).
gp:
  inputs: [polar, polar_fan]
  kernels: [matern32, matern52, rbf, rq]
  alpha_scales: [1.0, 1.2]
  holdout_planes: 3
  cv_folds: 3
  cv_n_starts: 1
  n_starts: 2
  max_iter: 100
  lpo_max_iter: 20
  standardise_target: true

# eq. 4.3 (used when the survey gives point time series instead of sigma per point)
fluctuation:
  annulus_width_m: 0.3
  idw_power: 2.0
  idw_epsilon_m: 0.05
  floor_mps: 0.01

# Lattices of the tabulated parts of the continuous field (x, y, z_fan steps, m); the survey
# points lie on the nodes, so the tabulation error there is float32 rounding only.
tables:
  sigma_step_m: [0.05, 0.05, 0.05]
  gp_mean_step_m: [0.1, 0.1, 0.05]
  gp_std_step_m: [0.2, 0.2, 0.1]
  error_points: 4000

profiles:
  smoke:
    search:
      losses: [soft_l1]
      f_scales: [1.5]
      gammas:
        - [0.05, 0.20, 0.70, 1.5, 2]
      search_starts: 1
      n_starts: 2
    gp:
      kernels: [matern32, matern52]
      alpha_scales: [1.0]
      cv_folds: 1
      n_starts: 1
      max_iter: 30
      lpo_max_iter: 5
    tables:
      gp_mean_step_m: [0.2, 0.2, 0.05]
      gp_std_step_m: [0.4, 0.4, 0.2]
      error_points: 500
