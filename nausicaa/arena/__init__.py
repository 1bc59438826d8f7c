"""Shared vocabulary of the Flight Arena: frames, volumes, the launch gate, outcomes."""

from nausicaa.arena.geometry import (
    EXIT_X,
    FOUR_FAN_LAYOUT,
    HALL,
    LAUNCH_GATE,
    LAUNCH_PLANE_X,
    NET_VOLUME,
    SAFE_VOLUME,
    SINGLE_FAN_LAYOUT,
    Box,
    LaunchGate,
    Outcome,
    random_fan_layout,
)

__all__ = [
    "Box",
    "EXIT_X",
    "FOUR_FAN_LAYOUT",
    "HALL",
    "LAUNCH_GATE",
    "LAUNCH_PLANE_X",
    "LaunchGate",
    "NET_VOLUME",
    "Outcome",
    "SAFE_VOLUME",
    "SINGLE_FAN_LAYOUT",
    "random_fan_layout",
]
