# Generated from pipeline.yaml by `nausicaa pipeline sync`; do not edit by hand.
# Declared but not implemented yet (left out): measurements, updraft, sizing, airframe, throws, sysid, discover, primitives, validate, compress, tune, ladder, bundle, replay
stages:
  report:
    cmd: nausicaa run report
    deps:
    - nausicaa/report
    outs:
    - artefacts/report
    always_changed: true
