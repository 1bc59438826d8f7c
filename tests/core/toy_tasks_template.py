"""Throwaway tasks for testing the framework (never part of the real pipeline)."""

from __future__ import annotations

import json
import time

from pydantic import BaseModel, Field

from nausicaa.core import Output, Task
from nausicaa.core.params import StageParams


class Counts(BaseModel):
    values: list[int]


class SourceParams(StageParams):
    n: int = Field(3, ge=1, le=1000)
    scale: float = 1.0


class Source(Task):
    Params = SourceParams
    outputs = (Output("counts.json", schema=Counts), Output("big.bin"))

    def run(self, params, inputs, ctx):
        ctx.write_json("counts.json", Counts(values=[int(i * params.scale) for i in range(params.n)]))
        ctx.path("big.bin").write_bytes(bytes(range(256)) * 64)
        return {"n": params.n}


class DoubleParams(StageParams):
    factor: int = 2


class Double(Task):
    Params = DoubleParams
    inputs = {"source": Source}
    outputs = (Output("doubled.json", schema=Counts),)

    def run(self, params, inputs, ctx):
        counts = inputs["source"].json("counts.json", Counts)
        ctx.write_json("doubled.json", Counts(values=[v * params.factor for v in counts.values]))
        return {"total": sum(counts.values) * params.factor}


class Total(Task):
    inputs = {"doubled": Double}
    outputs = (Output("total.json"),)

    def run(self, params, inputs, ctx):
        values = json.loads(inputs["doubled"].file("doubled.json").read_text())["values"]
        ctx.write_json("total.json", {"total": sum(values)})
        return {"total": sum(values)}


class IndependentParams(StageParams):
    label: str = "x"


class Independent(Task):
    Params = IndependentParams
    outputs = (Output("label.txt"),)

    def run(self, params, inputs, ctx):
        ctx.path("label.txt").write_text(params.label)
        return {}


class SlowParams(StageParams):
    interrupt: bool = False


class Interrupted(Task):
    """Writes part of its output, then is cut off as by Ctrl-C."""

    Params = SlowParams
    inputs = {"source": Source}
    outputs = (Output("partial.txt"),)

    def run(self, params, inputs, ctx):
        ctx.path("partial.txt").write_text("half")
        if params.interrupt:
            time.sleep(0.01)
            raise KeyboardInterrupt
        return {}
