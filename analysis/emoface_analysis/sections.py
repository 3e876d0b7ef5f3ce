"""The report's section bodies, one renderer per analysis: ``render(doc, table) -> None``.

A renderer writes paragraphs and tables (no heading: the report writes the section's title)
from its analysis's table, ``paper_*`` columns included. :func:`table` makes the common one:
an optional paragraph and one table of chosen columns.
"""

from __future__ import annotations

from typing import Callable, Sequence

import pandas as pd

from .factors import FACTORS
from .markup import Doc, display

__all__ = ["Render", "table", "identity", "main_effects", "factorial_effects", "interactions", "paired_tests"]

#: A section body: writes ``table`` (an analysis's result) into ``doc``.
Render = Callable[[Doc, pd.DataFrame], None]


def table(columns: Sequence[str], intro: str | None = None, rename: dict[str, str] | None = None) -> Render:
    """A renderer writing ``intro`` (when given) and the table's ``columns`` (renamed by
    ``rename``), numbers formatted by :func:`.markup.display`."""

    def render(doc: Doc, df: pd.DataFrame) -> None:
        if intro:
            doc.p(intro)
        doc.table(display(df, columns, rename))

    return render


def identity(doc: Doc, df: pd.DataFrame) -> None:
    """The identity tests, or a line saying that no trial showed a head sampled from the catalogue."""
    if df.empty:
        doc.p(
            "No trial showed a head sampled from the head catalogue (no protocol head is a list or a query), "
            "so there is no identity factor."
        )
        return
    doc.p(
        "Per factor of the catalogue head shown in the sampled conditions (head id, sex, age, ancestry), "
        "participant means over the expressions. between: each participant saw one level; one-way MANOVA, "
        "Hotelling–Lawley trace with R's F (exact for two levels: Hotelling's two-sample T²). within: every "
        "participant saw every level; Hotelling's T² of the contrast scores (each level − the first), as for "
        "morphology."
    )
    doc.table(display(df, ["factor", "design", "levels", "n", "trace", "T2", "F", "df1", "df2", "p", "note"]))


def main_effects(doc: Doc, df: pd.DataFrame) -> None:
    """Per factor (morphology, view): its levels as the heading, one table."""
    for f in ("morphology", "view"):
        fa = FACTORS[f]
        doc.h(3, f"{f}: a = {fa.a}, b = {fa.b}")
        cols = ["outcome", "mean_a", "mean_b", "F", "df1", "df2", "p"]
        cols += ["paper_mean_a", "paper_mean_b", "paper_F", "paper_p", "agrees"]
        ren = {
            "mean_a": f"mean {fa.a}",
            "mean_b": f"mean {fa.b}",
            "paper_mean_a": f"paper_mean {fa.a}",
            "paper_mean_b": f"paper_mean {fa.b}",
        }
        doc.table(display(df[df["effect"] == f], cols, ren))


def factorial_effects(doc: Doc, df: pd.DataFrame) -> None:
    """Per effect of the 2 × 2 (distance, intensity, distance:intensity), one table."""
    for eff in ("distance", "intensity", "distance:intensity"):
        if eff == "distance:intensity":
            ren = {"mean_a": "low − high at 1 m", "mean_b": "low − high at 3 m"}
        else:
            ren = {"mean_a": f"mean {FACTORS[eff].a}", "mean_b": f"mean {FACTORS[eff].b}"}
        doc.h(3, eff)
        cols = ["outcome", "mean_a", "mean_b", "F", "df1", "df2", "p", "paper_F", "paper_p", "agrees"]
        doc.table(display(df[df["effect"] == eff], cols, ren))


def interactions(doc: Doc, df: pd.DataFrame) -> None:
    """Per factor × expression interaction, one table with the Greenhouse–Geisser df and p."""
    for f in ("morphology", "view", "distance", "intensity"):
        doc.h(3, f"{f} × expression")
        cols = ["outcome", "eps", "df1_gg", "df2_gg", "F", "p_gg"]
        cols += ["paper_df1_gg", "paper_df2_gg", "paper_F", "paper_p", "agrees"]
        ren = {"df1_gg": "df (GG)", "df2_gg": "error df (GG)", "p_gg": "p (GG)"}
        doc.table(display(df[df["effect"] == f"{f}:expression"], cols, ren))


def _paper_noted(df: pd.DataFrame, paper_cols: Sequence[str]) -> pd.Series:
    m = pd.Series(False, index=df.index)
    for c in paper_cols:
        if c in df:
            m |= df[c].notna()
    return m


def paired_tests(doc: Doc, df: pd.DataFrame) -> None:
    """The paired t-tests with p < .05 or reported in the paper (all are in stats.json)."""
    keep = (df["p"] < 0.05) | _paper_noted(df, ["paper_t", "paper_p", "paper_mean_a"])
    doc.p(
        f"The {int(keep.sum())} of {len(df)} tests with p < .05 or reported in the paper; all are in stats.json "
        "(paired_tests). Not corrected for multiple comparisons, as in the paper."
    )
    cols = ["effect", "expression", "outcome", "mean_a", "mean_b", "t", "df", "p"]
    cols += ["paper_mean_a", "paper_mean_b", "paper_t", "paper_p", "agrees"]
    doc.table(display(df[keep], cols))
