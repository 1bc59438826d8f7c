"""Session-stratified train / held-out split with a fixed seed (Algorithm F.1, line 5)."""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence

import numpy as np


def stratified_split(groups: Sequence[str], heldout_fraction: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Indices (train, heldout): from every group (session, or surface x command magnitude) a share is held out.

    Each group with at least two members contributes round(fraction * size) held-out
    records, at least one; a group of one stays in training, because a record's
    session is the main source of launch variation and an unseen session should not
    be the only evidence in either set.
    """
    if not 0.0 < heldout_fraction < 1.0:
        raise ValueError(f"heldout_fraction must be in (0, 1), got {heldout_fraction}")
    rng = np.random.default_rng(seed)
    members: dict[str, list[int]] = defaultdict(list)
    for index, group in enumerate(groups):
        members[group].append(index)
    heldout: list[int] = []
    for group in sorted(members):
        indices = members[group]
        if len(indices) < 2:
            continue
        count = min(len(indices) - 1, max(1, round(heldout_fraction * len(indices))))
        heldout.extend(rng.choice(indices, size=count, replace=False).tolist())
    heldout_set = set(heldout)
    train = np.array([i for i in range(len(groups)) if i not in heldout_set], dtype=int)
    return train, np.array(sorted(heldout_set), dtype=int)


def with_fallback(fine: Sequence[str], coarse: Sequence[str]) -> list[str]:
    """Each record's fine group (surface x magnitude) where it has a partner there, else its coarse one (surface)."""
    counts: dict[str, int] = defaultdict(int)
    for group in fine:
        counts[group] += 1
    return [f if counts[f] > 1 else c for f, c in zip(fine, coarse)]
