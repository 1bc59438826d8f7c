# Stage `airframe`: the as-built glider (thesis App. E.5, F.1.1).
#
# components: Tables E.23-E.26, as listed (mass in g, location in cm in the build frame:
#   x aft from the wing leading edge, y to starboard, z down from the fuselage rod centreline).
#   `mirrored: true` is a right/left pair (two parts of mass_g each at +y and -y).
#   `extent_m` makes a part a uniform cuboid (chordwise, spanwise, thickness sides) instead of a
#   point mass; we give one to the parts whose own extent carries inertia:
#     - foam surfaces: chord x half-span x foam thickness (6 mm wing, 3 mm tail; Tables E.9, F.3),
#       the wing halves tilted by the 4.64 deg as-built dihedral;
#     - spar tube, spar adhesive, removed slot foam and the wing tapes: the full 0.764 m span
#       (tapes 10 mm wide, Table E.9); tail tapes the 0.364 m tail span;
#     - fuselage rod: 0.624 m, the length of 8.236 g of the 4/2 mm boom tube at 13.2 g/m (Table E.17).
#   Everything else (avionics, mounts, markers, ballast, residual adhesive) stays a point mass.
#
# surfaces: Tables F.3-F.4. The root leading edge is given in the build frame (m); the strip
#   table is generated relative to the computed CG. cd0 and oswald_e are the calibrated strip
#   values of Table F.4, which already include the Table F.9 scales (C_D0 x 3.0, e x 0.31).
#   incidence_deg is Table F.4's alpha_0 column, applied as alpha_eff = alpha + incidence: read as
#   eq. F.11's alpha - alpha_0 the tail's -3 deg would dive the glider, while the thesis' neutral
#   throws pitch up to a stall (see nausicaa/airframe/surfaces.py).

components:
  # Table E.23: avionics, servos and pushrods
  - {name: battery, mass_g: 9.380, location_cm: [2.400, 0, 1.625]}
  - {name: receiver, mass_g: 8.900, location_cm: [12.100, 0, 1.285]}
  - {name: aileron servo, mass_g: 4.000, location_cm: [5.700, 19.934, -1.968], mirrored: true}
  - {name: rudder servo, mass_g: 4.000, location_cm: [12.000, 1.500, -0.350]}
  - {name: elevator servo, mass_g: 4.000, location_cm: [12.000, -1.500, -0.350]}
  - {name: rudder pushrod, mass_g: 2.000, location_cm: [12.600, 2.700, 0]}
  - {name: elevator pushrod, mass_g: 2.000, location_cm: [12.600, -2.700, 0]}
  # Table E.24: mounts, boom and centre structure
  - {name: forward wing mount, mass_g: 3.854, location_cm: [4.618, 3.743, -1.054], mirrored: true}
  - {name: aft wing mount, mass_g: 3.854, location_cm: [11.813, 3.743, -1.054], mirrored: true}
  - {name: wing spar joiner, mass_g: 0.596, location_cm: [4.300, 0, -1.050]}
  - {name: centre module core, mass_g: 11.986, location_cm: [6.555, 0, 0.295]}
  - {name: horizontal tail mount, mass_g: 0.763, location_cm: [44.875, 1.469, 0.675], mirrored: true}
  - {name: vertical tail mount, mass_g: 0.679, location_cm: [43.815, 0, -1.456]}
  - {name: tail module core, mass_g: 0.795, location_cm: [44.385, 0, 0.400]}
  - {name: tail skid, mass_g: 1.000, location_cm: [39.431, 0, 0.937]}
  - {name: fuselage rod, mass_g: 8.236, location_cm: [18.400, 0, 0], extent_m: [0.624, 0, 0]}
  # Table E.25: lifting surfaces and reinforcements
  - {name: wing foam half, mass_g: 12.480, location_cm: [8.250, 19.037, -2.695], mirrored: true,
     extent_m: [0.165, 0.382, 0.006], dihedral_deg: 4.64}
  - {name: horizontal tail foam half, mass_g: 1.987, location_cm: [44.875, 9.100, 0.600], mirrored: true,
     extent_m: [0.091, 0.182, 0.003]}
  - {name: vertical tail foam, mass_g: 0.843, location_cm: [44.775, 0, -6.450], extent_m: [0.059, 0.003, 0.119]}
  - {name: wing spar tube, mass_g: 6.326, location_cm: [4.300, 0, -2.600], extent_m: [0, 0.764, 0]}
  - {name: wing spar adhesive, mass_g: 1.898, location_cm: [4.300, 0, -2.600], extent_m: [0, 0.764, 0]}
  - {name: removed spar slot foam, mass_g: -0.403, location_cm: [4.300, 0, -2.600], extent_m: [0, 0.764, 0]}
  - {name: bottom wing tape, mass_g: 1.438, location_cm: [4.250, 0, -2.845], extent_m: [0.010, 0.764, 0]}
  - {name: top wing tape, mass_g: 0.693, location_cm: [4.250, 0, -4.008], extent_m: [0.010, 0.764, 0]}
  - {name: horizontal tail bottom tape, mass_g: 1.274, location_cm: [45.425, 0, 0.743], extent_m: [0.010, 0.364, 0]}
  - {name: horizontal tail top tape, mass_g: 1.274, location_cm: [45.425, 0, 0.456], extent_m: [0.010, 0.364, 0]}
  - {name: vertical tail side tape, mass_g: 0.315, location_cm: [45.625, 0.157, -7.900], mirrored: true}
  # Table E.26: tracking markers, ballast and residual mass
  - {name: forward fuselage marker, mass_g: 1.600, location_cm: [-10.750, 0, 0]}
  - {name: wing leading edge marker, mass_g: 1.600, location_cm: [-0.750, 0, -1.200]}
  - {name: wingtip marker, mass_g: 1.600, location_cm: [4.500, 38.825, -3.940], mirrored: true}
  - {name: nose ballast, mass_g: 15.000, location_cm: [-7.500, 0, 0]}
  - {name: residual adhesive and manufacturing mass, mass_g: 5.737, location_cm: [38.372, 0, 0]}

surfaces:
  - name: wing
    orientation: horizontal
    strips: 12
    chord_m: 0.165
    span_m: 0.764
    root_leading_edge_build_m: [0.0, 0.0, -0.0115]
    dihedral_deg: 4.64
    cd0: 0.054
    oswald_e: 0.2542
    incidence_deg: 0.057
    control: {axis: aileron, chord_fraction: 0.30, span_fraction: [0.30, 0.85], effectiveness: 1.0, antisymmetric: true}
  - name: horizontal tail
    orientation: horizontal
    strips: 8
    chord_m: 0.091
    span_m: 0.364
    root_leading_edge_build_m: [0.40325, 0.0, 0.0060]
    cd0: 0.060
    oswald_e: 0.2418
    incidence_deg: -3.0
    control: {axis: elevator, chord_fraction: 0.30, span_fraction: [0.0, 1.0], effectiveness: -1.0}
  - name: vertical tail
    orientation: vertical
    strips: 4
    chord_m: 0.059
    span_m: 0.119
    root_leading_edge_build_m: [0.41825, 0.0, -0.0050]
    cd0: 0.060
    oswald_e: 0.2325
    incidence_deg: 0.0
    control: {axis: rudder, chord_fraction: 0.35, span_fraction: [0.0, 1.0], effectiveness: 1.0}
