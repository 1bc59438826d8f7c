"""System identification: replay launch records, fit the residual parameters theta_aero (6.17), select, audit."""
