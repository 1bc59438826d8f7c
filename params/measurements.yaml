# Stage `measurements`: the updraft survey (thesis 4.1, App. C).
#
# source: `twin` surveys the virtual arena (nausicaa.twin); a path reads real data instead:
#   a measurements folder (grid.csv, timeseries.csv, layouts.json) or the thesis updraft folder
#   (single_fan_grid.csv, four_fan_grid.csv, layouts.json), absolute or relative to the project root.
source: twin
seed: 0

# Twin only. The thesis campaign: both layouts on the 195-point x 7-plane grid with the six point
# records of App. C.3, plus the single-fan sweeps of outlet height (0.245 / 0.425 m against the
# 0.330 m baseline) and fan speed (8800 rpm against 9600), which took point records only.
cases:
  single: {fans: single}
  four: {fans: four}
  single_outlet_0245: {fans: single, outlet_height_m: 0.245, grid: false}
  single_outlet_0425: {fans: single, outlet_height_m: 0.425, grid: false}
  single_speed_8800: {fans: single, speed_rpm: 8800.0, grid: false}

# 15 readings at 1 Hz per point; sigma_mps is left to eq. 4.3 (from the point records), as the
# thesis assigned it. The fan-field physics keeps its calibrated defaults (nausicaa/twin/fans.py).
procedure:
  n_samples: 15
  sample_interval_s: 1.0
  grid_sigma: timeseries

# No smoke overlay: the whole twin campaign takes well under a second.
