"""The virtual arena: a ground-truth Flight Arena richer than the models the pipeline fits (DESIGN.md section 6).

- ``fans``: the truth fan field W(p, t) (swirling, merging annular jets with turbulence);
- ``survey``: the anemometer survey that measures it in the thesis' format;
- ``airframe``, ``glider``: the Appendix F glider plus named truth effects;
- ``instruments``: the virtual Vicon (and the lab's state processing) and the RC command chain;
- ``launches``: system-identification launches flown and observed as throw records;
- ``generate``: the twin's data written to disk as the lab's would be;
- ``calibrate``: how the fan field's defaults were fitted to the thesis grids.

Model packages never import this one: the twin is what they are tested against.
"""
