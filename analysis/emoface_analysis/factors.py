"""Factors and conditions of the paper's protocol (participant means: :mod:`.means`).

Factors and their conditions (the paper's protocol, ``broekens2010``):

============== ======================== =========================== ===================
factor         level a                  level b                     conditions
============== ======================== =========================== ===================
morphology     female (3)               male (1)                    1 vs 3
view           frontal (1)              lateral (6)                 1 vs 6
distance       1 m (1, 4)               3 m (2, 5)                  2 × 2 with intensity
intensity      low (4, 5)               high (1, 2)                 2 × 2 with distance
============== ======================== =========================== ===================

Differences and t values are always level a − level b, the direction in which the paper reports
them (female − male, frontal − lateral, low − high).
"""

from __future__ import annotations

from dataclasses import dataclass

from .tidy import Design

__all__ = ["FACTORS", "Factor", "DI_CELLS", "PROFILE_CONDITIONS", "check_paper_design"]

#: Conditions pooled for the expression profiles (section 3.2): male 1 m, male 3 m, female 1 m.
PROFILE_CONDITIONS = (1, 2, 3)


@dataclass(frozen=True)
class Factor:
    """A two-level factor: level a's and level b's conditions (averaged within a level)."""

    name: str
    a: str
    b: str
    a_conditions: tuple[int, ...]
    b_conditions: tuple[int, ...]


FACTORS: dict[str, Factor] = {
    "morphology": Factor("morphology", "female", "male", (3,), (1,)),
    "view": Factor("view", "frontal", "lateral", (1,), (6,)),
    "distance": Factor("distance", "1 m", "3 m", (1, 4), (2, 5)),
    "intensity": Factor("intensity", "low", "high", (4, 5), (1, 2)),
}

#: The 2 × 2 distance × intensity cells: condition id → (distance level, intensity level).
DI_CELLS = {1: ("1 m", "high"), 2: ("3 m", "high"), 4: ("1 m", "low"), 5: ("3 m", "low")}

_EXPECTED = {
    1: ("high", "male", 1.0, "frontal"),
    2: ("high", "male", 3.0, "frontal"),
    3: ("high", "female", 1.0, "frontal"),
    4: ("low", "male", 1.0, "frontal"),
    5: ("low", "male", 3.0, "frontal"),
    6: ("high", "male", 1.0, "lateral"),
}


def check_paper_design(design: Design) -> None:
    """Raise ValueError unless conditions 1–6 are the paper's (gain, head, distance, view)."""
    for cid, want in _EXPECTED.items():
        c = design.conditions.get(cid)
        if c is None:
            raise ValueError(f"protocol {design.protocol_id!r} has no condition {cid}; the paper's analyses need 1–6")
        got = (c["gain"], c["head"], float(c["distance"]), c["view"])
        if got != want:
            raise ValueError(
                f"protocol {design.protocol_id!r} condition {cid} is (gain, head, distance, view) = {got}, "
                f"the paper's analyses expect {want}"
            )
