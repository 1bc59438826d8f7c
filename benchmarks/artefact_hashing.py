"""Hashing and verification time of a 100 MB artefact (target: at most 1 s for seal + verify).

Run: .venv/bin/python benchmarks/artefact_hashing.py
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from nausicaa.core.artefact import ArtefactWriter, Manifest, load_artefact

SIZE_MB = 100
REPEATS = 5


def make_manifest() -> Manifest:
    return Manifest(stage="bench", task="bench:Bench", profile="thesis", params_sha256="sha256:0",
                    code_sha256="sha256:0", inputs={}, files={})


def main() -> None:
    payload = np.random.default_rng(0).integers(0, 256, SIZE_MB * 2**20, dtype=np.uint8).tobytes()
    seal_times, verify_times = [], []
    with tempfile.TemporaryDirectory() as tmp:
        target = Path(tmp) / "bench"
        for _ in range(REPEATS):
            with ArtefactWriter(target) as writer:
                (writer.tmp / "part_a.bin").write_bytes(payload[: len(payload) // 2])
                (writer.tmp / "part_b.bin").write_bytes(payload[len(payload) // 2 :])
                start = time.perf_counter()
                writer.seal(make_manifest())
                seal_times.append(time.perf_counter() - start)
            start = time.perf_counter()
            load_artefact(target)
            verify_times.append(time.perf_counter() - start)
    seal, verify = statistics.median(seal_times), statistics.median(verify_times)
    print(f"artefact size: {SIZE_MB} MB in 2 files, {REPEATS} repeats")
    print(f"seal (hash + manifest + rename), median: {seal:.3f} s  ({SIZE_MB / seal:.0f} MB/s)")
    print(f"load with verification, median:          {verify:.3f} s  ({SIZE_MB / verify:.0f} MB/s)")
    print(f"seal + verify: {seal + verify:.3f} s (target <= 1 s): {'PASS' if seal + verify <= 1.0 else 'MISS'}")


if __name__ == "__main__":
    main()
