# Generated from pipeline.yaml by `nausicaa pipeline sync`; do not edit by hand.
# Declared but not implemented yet (left out): primitives, validate, compress, tune, ladder, bundle, replay
stages:
  measurements:
    cmd: nausicaa run measurements
    deps:
    - params/measurements.yaml
    - nausicaa/lab
    - nausicaa/twin
    - nausicaa/updraft
    outs:
    - artefacts/measurements
  updraft:
    cmd: nausicaa run updraft
    deps:
    - params/updraft.yaml
    - artefacts/measurements
    - nausicaa/updraft
    outs:
    - artefacts/updraft
  sizing:
    cmd: nausicaa run sizing
    deps:
    - params/sizing.yaml
    - nausicaa/design
    outs:
    - artefacts/sizing
  airframe:
    cmd: nausicaa run airframe
    deps:
    - params/airframe.yaml
    - nausicaa/airframe
    - nausicaa/dynamics
    outs:
    - artefacts/airframe
  throws:
    cmd: nausicaa run throws
    deps:
    - params/throws.yaml
    - nausicaa/dynamics
    - nausicaa/flight
    - nausicaa/lab
    - nausicaa/twin
    outs:
    - artefacts/throws
  sysid:
    cmd: nausicaa run sysid
    deps:
    - params/sysid.yaml
    - artefacts/airframe
    - artefacts/throws
    - nausicaa/dynamics
    - nausicaa/flight
    - nausicaa/sysid
    outs:
    - artefacts/sysid
  discover:
    cmd: nausicaa run discover
    deps:
    - params/discover.yaml
    - artefacts/sysid
    - artefacts/throws
    - nausicaa/discovery
    - nausicaa/dynamics
    - nausicaa/flight
    - nausicaa/sysid
    outs:
    - artefacts/discover
  report:
    cmd: nausicaa run report
    deps:
    - nausicaa/report
    outs:
    - artefacts/report
    always_changed: true
