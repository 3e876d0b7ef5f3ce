"""Synthetic participants: results documents valid under ``schemas/results.schema.json``.

A simple generative model with planted ("true") effects, for fixtures, the end-to-end test and
power simulations. It is not the study's simulated participant (src/study, TypeScript); it
only needs to produce valid documents whose statistics are known.

The model, on the 0–1 scale of the rescaled ratings, for participant p, condition c,
expression e and label l::

    x = clip(BASE[e][l] * gain(c) + bias_p * [BASE[e][l] > 0.1] + noise, 0, 1)
    rating = round(1 + 4 x)                    # 5-point scale

where ``gain(c)`` multiplies by ``1 − intensity`` in the low-intensity conditions (4, 5), by
``1 − distance`` at 3 m (2, 5), by ``1 − view`` in the lateral view (6) and by
``1 + morphology`` for the female head (3). So ``Effects(intensity=0.4)`` makes every label's
perceived intensity 40 % lower at low gain. Naturalness is a participant trait correlated
(``trait_correlation``) with the participant's rating bias, so the naturalness–target-intensity
correlation across participants (section 3.1.3) can be planted too. nrShows is 1 + Poisson.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from datetime import datetime, timedelta, timezone
from pathlib import Path
from typing import Any

import numpy as np

from .io import load_default_protocol

__all__ = ["Effects", "BASE_PROFILE", "simulate_participant", "simulate_study", "write_study"]

#: Mean rescaled rating of each label (columns) for each expression (rows) at high intensity,
#: roughly the paper's Figure 7 profiles. Labels not listed: 0.02.
BASE_PROFILE: dict[str, dict[str, float]] = {
    "joy": {"joy": 0.55, "enthusiastic": 0.3, "surprised": 0.1, "evil": 0.06},
    "sad": {"sad": 0.6, "frustrated": 0.22, "afraid": 0.06},
    "angry": {"angry": 0.48, "furious": 0.35, "frustrated": 0.25, "disgusted": 0.1, "evil": 0.1},
    "surprised": {"surprised": 0.56, "afraid": 0.3, "enthusiastic": 0.12},
    "disgusted": {"disgusted": 0.36, "angry": 0.16, "frustrated": 0.16, "furious": 0.1},
    "afraid": {"afraid": 0.54, "surprised": 0.26, "sad": 0.06},
    "enthusiastic": {"enthusiastic": 0.32, "joy": 0.42, "surprised": 0.3},
    "furious": {"furious": 0.4, "angry": 0.45, "frustrated": 0.15, "surprised": 0.1},
    "frustrated": {"frustrated": 0.16, "sad": 0.42, "angry": 0.12},
    "evil": {"evil": 0.44, "joy": 0.16, "angry": 0.12},
}
_FLOOR = 0.02


@dataclass(frozen=True)
class Effects:
    """True effects, as proportional changes of every label's perceived intensity.

    Attributes
    ----------
    intensity : float
        Reduction at low gain (conditions 4, 5); the paper found about 0.35.
    morphology : float
        Increase for the female head (condition 3).
    view : float
        Reduction in the lateral view (condition 6).
    distance : float
        Reduction at 3 m (conditions 2, 5).
    noise : float
        SD of the trial noise on the 0–1 scale.
    bias_sd : float
        SD of the participants' rating bias on the 0–1 scale.
    trait_correlation : float
        Correlation of a participant's naturalness trait with their rating bias.
    replays : float
        Mean number of replays (nrShows − 1).
    identity : dict
        Proportional changes by catalogue head id or by a value of its sex, age or ancestry
        (e.g. ``{"old": -0.2}``), for trials that show a sampled head (``heads`` of
        :func:`simulate_participant`); the changes of a head's id and values multiply.
    """

    intensity: float = 0.0
    morphology: float = 0.0
    view: float = 0.0
    distance: float = 0.0
    noise: float = 0.12
    bias_sd: float = 0.08
    trait_correlation: float = 0.5
    replays: float = 0.8
    identity: dict[str, float] = field(default_factory=dict)
    profile: dict[str, dict[str, float]] = field(default_factory=lambda: BASE_PROFILE)


def _gain(cond: dict[str, Any], eff: Effects, identity: dict[str, Any] | None = None) -> float:
    g = 1.0
    for k in ("id", "sex", "age", "ancestry") if identity else ():
        g *= 1 + eff.identity.get(identity[k], 0.0)
    if cond["gain"] == "low":
        g *= 1 - eff.intensity
    if cond["distance"] >= 3:
        g *= 1 - eff.distance
    if cond["view"] == "lateral":
        g *= 1 - eff.view
    if cond["head"] == "female":
        g *= 1 + eff.morphology
    return g


def _iso(t: datetime) -> str:
    return t.strftime("%Y-%m-%dT%H:%M:%S.") + f"{t.microsecond // 1000:03d}Z"


def simulate_participant(
    rng: np.random.Generator,
    index: int,
    effects: Effects = Effects(),
    protocol: dict[str, Any] | None = None,
    start: datetime = datetime(2026, 1, 5, 9, 0, tzinfo=timezone.utc),
    detail: bool = True,
    heads: dict[str, list[dict[str, Any]]] | None = None,
) -> dict[str, Any]:
    """One results document for participant ``index`` (ids ``sim-001`` …).

    Parameters
    ----------
    rng : numpy.random.Generator
        The only source of randomness.
    index : int
    effects : Effects
    protocol : dict, optional
        Defaults to the paper's protocol (broekens2010).
    start : datetime
        Start time of participant 0; each next one starts an hour later.
    detail : bool
        False leaves out the optional per-show timing fields and the per-trial label order and
        save time (smaller files, e.g. for committed fixtures).
    heads : dict, optional
        For protocol heads that sample the catalogue: head name → its catalogue heads
        (``id``, ``sex``, ``age``, ``ancestry``). Participant ``index`` sees, in the j-th condition
        naming that head (protocol order), head ``(index + j) mod k`` (a cyclic Latin square; the
        study's own counterbalancing is src/study/head-sample.ts), recorded as the trial's
        ``identity``.
    """
    proto = protocol or load_default_protocol()
    labels = [lab["id"] for lab in proto["labels"]]
    conds = {c["id"]: c for c in proto["conditions"]}
    shown: dict[int, dict[str, Any]] = {}
    for name, hs in (heads or {}).items():
        naming = [c["id"] for c in proto["conditions"] if c["head"] == name]
        for j, cid in enumerate(naming):
            h = hs[(index + j) % len(hs)]
            shown[cid] = {k: h[k] for k in ("id", "sex", "age", "ancestry")}
    pts = proto["scale"]["points"]
    npts = proto["naturalness"]["points"]
    z = rng.standard_normal(2)
    bias = effects.bias_sd * z[0]
    rho = effects.trait_correlation
    nat_trait = 0.5 + 0.15 * (rho * z[0] + np.sqrt(1 - rho**2) * z[1])

    label_order = [labels[i] for i in rng.permutation(len(labels))]
    plan = [(c, e) for c in conds for e in proto["expressions"]]
    plan = [plan[i] for i in rng.permutation(len(plan))]
    t0 = start + timedelta(hours=index)
    clock = t0 + timedelta(minutes=2)

    def trial(i: int, cid: int, expr: str, practice: bool) -> dict[str, Any]:
        nonlocal clock
        c = conds[cid]
        g = _gain(c, effects, shown.get(cid))
        prof = effects.profile.get(expr, {})
        ratings = {}
        for lab in labels:
            base = prof.get(lab, _FLOOR)
            x = base * g + (bias if base > 0.1 else 0.0) + effects.noise * rng.standard_normal()
            ratings[lab] = int(np.clip(np.rint(1 + (pts - 1) * np.clip(x, 0, 1)), 1, pts))
        nat = np.clip(nat_trait + 0.2 * rng.standard_normal(), 0, 1)
        nr = 1 + int(rng.poisson(effects.replays))
        shows = []
        first_show = clock
        for k in range(nr):
            show = (
                {
                    "startedAt": _iso(clock),
                    "startMs": round(1000.0 * (clock - t0).total_seconds(), 1),
                    "trigger": "auto" if k == 0 else "replay",
                    "onsetMs": 400.0,
                    "holdMs": 300.0,
                    "decayMs": 300.0,
                    "totalMs": 1000.0,
                    "frames": 60,
                    "droppedFrames": 0,
                    "refreshHz": 60.0,
                    "timingOk": True,
                    "interrupted": False,
                }
                if detail
                else {"startedAt": _iso(clock), "trigger": "auto" if k == 0 else "replay"}
            )
            shows.append(show)
            clock += timedelta(milliseconds=int(1500 + rng.integers(0, 1500)))
        # response time: from the first show's start to the submit, ms
        rt = float(round((clock - first_show).total_seconds() * 1000 + int(rng.integers(2000, 9000))))
        clock += timedelta(milliseconds=rt)
        out = {
            "index": i,
            "practice": practice,
            "conditionId": cid,
            "condition": {
                "head": c["head"],
                "distance": c["distance"],
                "view": c["view"],
                "intensity": proto["gains"][c["gain"]],
            },
            **({"identity": shown[cid]} if cid in shown else {}),
            "expression": expr,
            "ratings": ratings,
            "naturalness": int(np.clip(np.rint(1 + (npts - 1) * nat), 1, npts)),
            "nrShows": nr,
            "shows": shows,
            "responseTimeMs": rt,
        }
        if detail:
            out["labelOrder"] = label_order
            out["savedAt"] = _iso(clock)
        return out

    trials = []
    for p in proto.get("practice", []):
        trials.append(trial(len(trials), p["conditionId"], p["expression"], True))
    for cid, e in plan:
        trials.append(trial(len(trials), cid, e, False))
    pid = f"sim-{index + 1:03d}"
    return {
        "schemaVersion": "emoface-results/1",
        "emofaceVersion": "0.1.0-sim",
        "protocol": proto,
        "participant": {"id": pid, "age": int(rng.integers(20, 40)), "gender": None, "culture": None},
        "session": {
            "id": f"{pid}-s1",
            "seed": int(rng.integers(0, 2**32)),
            "labelOrder": label_order,
            "trialOrder": [{"conditionId": c, "expression": e} for c, e in plan],
            "startedAt": _iso(t0),
            "completedAt": _iso(clock),
            "userAgent": "emoface-analysis simulator",
            "viewport": {"width": 1280, "height": 800},
            "devicePixelRatio": 1,
        },
        "trials": trials,
    }


def simulate_study(
    n: int,
    effects: Effects = Effects(),
    seed: int = 0,
    protocol: dict[str, Any] | None = None,
    detail: bool = True,
    heads: dict[str, list[dict[str, Any]]] | None = None,
) -> list[dict[str, Any]]:
    """``n`` participants' documents from one seeded generator (same seed → same documents);
    ``heads`` as in :func:`simulate_participant`."""
    rng = np.random.default_rng(seed)
    proto = protocol or load_default_protocol()
    return [simulate_participant(rng, i, effects, proto, detail=detail, heads=heads) for i in range(n)]


def write_study(docs: list[dict[str, Any]], out: str | Path, export: bool = False) -> list[Path]:
    """Write documents as one file per session into folder ``out``, or as one server export file.

    Returns the paths written.
    """
    out = Path(out)
    if export:
        out.parent.mkdir(parents=True, exist_ok=True)
        body = {
            "schemaVersion": "emoface-results-export/1",
            "exportedAt": docs[-1]["session"]["completedAt"],
            "results": docs,
        }
        out.write_text(json.dumps(body, separators=(",", ":")) + "\n", encoding="utf-8")
        return [out]
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for d in docs:
        p = out / f"{d['session']['id']}.json"
        p.write_text(json.dumps(d, indent=1) + "\n", encoding="utf-8")
        paths.append(p)
    return paths
