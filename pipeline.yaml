# The declarative stage list: the single source of the DAG. dvc.yaml is generated
# from it by `nausicaa pipeline sync`; `nausicaa pipeline check` fails on drift.
# Each stage: task (module:Class), params file, inputs (input name -> upstream stage),
# outputs (files in artefacts/<stage>/).
stages:
  measurements:
    description: anemometer mean grids and point time series (lab data or the virtual arena's survey)
    task: nausicaa.lab.task:Measurements
    params: params/measurements.yaml
    outputs: [grid.csv, timeseries.csv, layouts.json]
  updraft:
    description: fluctuation field and the four updraft surrogates per fan configuration
    task: nausicaa.updraft.task:UpdraftFit
    params: params/updraft.yaml
    inputs: {measurements: measurements}
    outputs: [surrogates.json, metrics.csv, search.csv, fields.npz, maps.png, errors.png, fluctuation.png]
  sizing:
    description: AeroSandbox sizing, multistart, uncertainty scenarios, sensitivities, objective profile
    task: nausicaa.design.task:Sizing
    params: params/sizing.yaml
    outputs: [design.json, comparison.csv, multistart.csv, candidates.csv, scenarios.csv, sensitivities.csv, robustness_map.png, three_view.png, profile.csv, objective_profile.png]
  airframe:
    description: as-built mass, CG, inertia and the 24-strip table
    task: nausicaa.airframe.task:Airframe
    params: params/airframe.yaml
    outputs: [mass_properties.json, strips.json, strips.png]
  throws:
    description: system-identification launch records (lab CSV folders, MCAP, or the virtual arena)
    task: nausicaa.lab.task:Throws
    params: params/throws.yaml
    outputs: [throws.mcap, index.csv]
  sysid:
    description: calibrated plant parameters and held-out replay metrics
    task: nausicaa.sysid.task:SystemIdentification
    params: params/sysid.yaml
    inputs: {airframe: airframe, throws: throws}
    outputs: [plant.json, calibration.json, candidates.csv, heldout.csv, replay_overlay.png]
  discover:
    description: residuals traced to named missing effects, refit, before/after errors
    task: nausicaa.discovery.task:Discover
    params: params/discover.yaml
    inputs: {sysid: sysid, throws: throws}
    outputs: [effects.json, candidates.csv, adopt.yaml, residuals.csv, replay_errors.csv, residuals.png, coefficients.png, replay_errors.png]
  primitives:
    description: dense LQR-stabilised manoeuvre primitive library
    task: nausicaa.primitives.task:BuildPrimitives
    params: params/primitives.yaml
    inputs: {sysid: sysid, updraft: updraft}
    outputs: [library.json]
  validate:
    description: held-out evidence records per primitive variant
    task: nausicaa.primitives.task:ValidatePrimitives
    params: params/validate.yaml
    inputs: {primitives: primitives, updraft: updraft}
    outputs: [evidence.json]
  compress:
    description: five library tiers by medoid compression
    task: nausicaa.primitives.task:CompressLibrary
    params: params/compress.yaml
    inputs: {validate: validate}
    outputs: [tiers.json]
  tune:
    description: frozen viability-governor settings
    task: nausicaa.governor.task:TuneGovernor
    params: params/tune.yaml
    inputs: {compress: compress, updraft: updraft}
    outputs: [governor.json]
  ladder:
    description: simulated mission ladder by environment, launch speed, memory and tier
    task: nausicaa.mission.task:MissionLadder
    params: params/ladder.yaml
    inputs: {tune: tune, compress: compress, updraft: updraft}
    outputs: [missions.csv]
  bundle:
    description: frozen, hash-chained controller bundle for nausicaa fly
    task: nausicaa.flight.task:Bundle
    params: params/bundle.yaml
    inputs: {tune: tune, compress: compress, sysid: sysid, airframe: airframe}
    outputs: [bundle.json]
  replay:
    description: simulation against real flight logs, per throw
    task: nausicaa.flight.task:ReplayFlights
    params: params/replay.yaml
    inputs: {bundle: bundle, throws: throws}
    outputs: [replay.csv]
  report:
    description: reports/index.html from every artefact present
    task: nausicaa.report.task:Report
    outputs: [index.html]
