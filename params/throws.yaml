# Stage `throws`: system-identification launch records (thesis 6.2.3, App. F.1.2).
#
# source: `twin` launches the virtual arena's glider; a path imports real data instead: a folder
#   holding the lab's throw folders (cal/<block>/<session>/<case>/vNNN/, flights/<case>/<session>/throw_NNN/)
#   and/or .mcap files, or one .mcap file; absolute or relative to the project root.
source: twin
seed: 0

# Twin only: the calibration campaign of the thesis lab, re-enacted. Four blocks of 30 launches:
# neutral (n30) and sustained steps on one surface 0.16 s after the launch (pa30, pe30, pr30),
# the launch state drawn inside X_launch with the spread of the real calibration launches.
# The truth glider carries its default truth effects (nausicaa/twin/glider.py: DEFAULT_EFFECTS);
# list `campaign.glider.effects` here to plant others, or `{}` for the plant itself.
campaign:
  blocks:
    n30: {axis: neutral, throws: 30}
    pa30: {axis: aileron, amplitudes: [-0.8, -0.4, -0.2, 0.2, 0.4, 0.8], throws: 30}
    pe30: {axis: elevator, amplitudes: [-0.4, -0.2, 0.2, 0.4], throws: 30}
    pr30: {axis: rudder, amplitudes: [-0.6, -0.4, 0.4, 0.6], throws: 30}
  throws_per_session: 10
  duration_s: 3.0
  fans: none

profiles:
  smoke:
    campaign:
      blocks:
        n30: {throws: 4}
        pa30: {throws: 4}
        pe30: {throws: 4}
        pr30: {throws: 4}
