"""From validated results documents to tidy trial tables.

Outcomes per (non-practice) trial, all on 0–1 except nrShows:

* one column per rating label (label id), rescaled ``(rating - 1) / (points - 1)``
  (``(r - 1) / 4`` on the paper's 5-point scale);
* ``naturalness``, rescaled likewise with the naturalness scale's points;
* ``nrShows``: first show plus replays, as recorded;
* ``mean_intensity``: the mean of the label columns;
* ``target_intensity``: the label column whose id equals the expression id (NaN when the
  expression has no label of its own).

Design columns include the catalogue head a trial showed (``head_id``, ``head_sex``,
``head_age``, ``head_ancestry``, from the trial's ``identity``) when the protocol's head samples
the head catalogue; they are empty (None) otherwise.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
import pandas as pd

from .io import InputError, ResultsDocument

__all__ = ["Design", "trials_frame", "long_frame", "design_of", "DESIGN_COLUMNS"]

#: Columns that describe a trial rather than measure it.
DESIGN_COLUMNS = [
    "participant",
    "session",
    "source",
    "trial",
    "condition_id",
    "head",
    "head_id",
    "head_sex",
    "head_age",
    "head_ancestry",
    "distance",
    "view",
    "gain",
    "gain_name",
    "expression",
]


class Design:
    """The labels, expressions and outcome names shared by every document of an analysis.

    Attributes
    ----------
    labels : list of str
        Label ids in protocol order.
    expressions : list of str
        Expression ids in protocol order.
    outcomes : list of str
        labels + naturalness, nrShows, mean_intensity, target_intensity (the paper's 14).
    mv_outcomes : list of str
        The 13 linearly independent outcomes of the multivariate tests (``mean_intensity`` left
        out: it is the mean of the labels).
    conditions : dict
        Condition id → the protocol's condition object.
    """

    def __init__(self, protocol: dict[str, Any]):
        self.protocol_id = protocol["id"]
        self.labels = [lab["id"] for lab in protocol["labels"]]
        self.expressions = list(protocol["expressions"])
        self.conditions = {c["id"]: c for c in protocol["conditions"]}
        self.points = protocol["scale"]["points"]
        self.naturalness_points = protocol["naturalness"]["points"]
        self.outcomes = self.labels + ["naturalness", "nrShows", "mean_intensity", "target_intensity"]
        self.mv_outcomes = self.labels + ["naturalness", "nrShows", "target_intensity"]

    def key(self) -> tuple:
        return (tuple(self.labels), tuple(self.expressions), self.points, self.naturalness_points)


def design_of(docs: Sequence[ResultsDocument]) -> Design:
    """The common design of ``docs``; raises InputError when their protocols disagree."""
    first = Design(docs[0].data["protocol"])
    for d in docs[1:]:
        other = Design(d.data["protocol"])
        if other.key() != first.key():
            raise InputError(
                d.source,
                "$.protocol",
                f"protocol {other.protocol_id!r} has other labels, expressions or scales than "
                f"{first.protocol_id!r} in {docs[0].source}; analyse them separately",
            )
    return first


def trials_frame(docs: Sequence[ResultsDocument], progress=None) -> tuple[pd.DataFrame, Design]:
    """One row per real trial (practice trials and pilot sessions excluded).

    Parameters
    ----------
    docs : sequence of ResultsDocument
    progress : callable, optional

    Returns
    -------
    trials : DataFrame
        :data:`DESIGN_COLUMNS` followed by ``design.outcomes`` and ``responseTimeMs``.
    design : Design
    """
    design = design_of(docs)
    rows = []
    n_practice = 0
    seen_participants: dict[str, str] = {}
    for d in docs:
        doc = d.data
        if doc["session"].get("pilot"):
            if progress:
                progress(f"skipped pilot session {doc['session']['id']} ({d.source})")
            continue
        pid = doc["participant"]["id"]
        if pid in seen_participants:
            raise InputError(
                d.source, "$.participant.id", f"participant {pid!r} also has a session in {seen_participants[pid]}"
            )
        seen_participants[pid] = d.source
        conds = {c["id"]: c for c in doc["protocol"]["conditions"]}
        for t in doc["trials"]:
            if t["practice"]:
                n_practice += 1
                continue
            c = conds[t["conditionId"]]
            row = {
                "participant": pid,
                "session": doc["session"]["id"],
                "source": d.source,
                "trial": t["index"],
                "condition_id": t["conditionId"],
                "head": t["condition"]["head"],
                **{f"head_{k}": t.get("identity", {}).get(k) for k in ("id", "sex", "age", "ancestry")},
                "distance": float(t["condition"]["distance"]),
                "view": t["condition"]["view"],
                "gain": float(t["condition"]["intensity"]),
                "gain_name": c["gain"],
                "expression": t["expression"],
            }
            for lab in design.labels:
                row[lab] = (t["ratings"][lab] - 1) / (design.points - 1)
            row["naturalness"] = (t["naturalness"] - 1) / (design.naturalness_points - 1)
            row["nrShows"] = float(t["nrShows"])
            row["mean_intensity"] = float(np.mean([row[lab] for lab in design.labels]))
            row["target_intensity"] = row[t["expression"]] if t["expression"] in design.labels else np.nan
            row["responseTimeMs"] = float(t["responseTimeMs"])
            rows.append(row)
    if progress:
        progress(
            f"{len(rows)} trials from {len(seen_participants)} participants ({n_practice} practice trials excluded)"
        )
    if not rows:
        raise InputError(docs[0].source, "$.trials", "no non-practice trials in any document")
    df = pd.DataFrame(rows, columns=DESIGN_COLUMNS + design.outcomes + ["responseTimeMs"])
    return df, design


def long_frame(trials: pd.DataFrame, design: Design) -> pd.DataFrame:
    """The tidy long form: one row per trial × outcome (``outcome``, ``value``)."""
    return trials.melt(id_vars=DESIGN_COLUMNS, value_vars=design.outcomes, var_name="outcome", value_name="value")
