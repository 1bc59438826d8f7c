# Stage `discover`: trace the calibrated plant's residuals to named effects it lacks (issue 8; thesis 6.2.3, 7.2).
#
# Equation error from the Vicon poses (Savitzky-Golay second derivatives on the frame clock) minus
# the calibrated plant's prediction at the measured state and realised surface state; attribution
# to the candidate library (nausicaa/discovery/candidates.py: default_library) by the cross-validated
# lasso across throws, a bootstrap over throws and Benjamini-Hochberg FDR control; a candidate is
# found only if it is significant AND lowers the held-out replay error by min_heldout_improvement,
# throw by throw (Wilcoxon signed-rank at heldout_alpha).
differentiation:
  window_s: 0.15          # acceleration filter window (31 frames at 200 Hz), polynomial order 3
  state_window_s: 0.05    # the states the model is evaluated at
  polyorder: 3
  max_gap_s: 0.03         # a longer dropout masks the samples whose window spans it
attribution:
  cv_folds: 5
  one_standard_error: true
  bootstrap_draws: 500
  interval: 0.95
  fdr: 0.05
min_heldout_improvement: 0.05   # of the calibrated plant's held-out replay error (median over throws)
heldout_alpha: 0.05             # one-sided Wilcoxon signed-rank test that the per-throw errors fall
max_found: 5
refine_iterations: 4
refit: true               # recalibrate with sysid's Calibrator, the found effects in its prior
# candidates: null        # null = the default library; list candidates here to replace it, or
extra_candidates: []      # add to it, e.g. {name: Cl_beta_transition, step: 0.01,
                          #   effect: {name: residual_coefficient, target: Cl, feature: beta, regime: transition}}

profiles:
  smoke:
    attribution:
      bootstrap_draws: 200
    refine_iterations: 2
