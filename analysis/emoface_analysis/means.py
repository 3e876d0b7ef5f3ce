"""Cell means and participant means: the one place every analysis and figure gets them from.

The complete-case rule
----------------------
A participant enters an analysis only with **every cell of that analysis**: each condition the
analysis uses × each expression in the data (the expressions of :func:`cell_means`' output).
That is what the paper's repeated-measures (M)ANOVAs in SPSS do (listwise deletion), and the
paired tests, tables and figures follow the same rule so that their means and n agree. A
participant missing a cell is left out only of the analyses that use that cell's condition;
the ``n`` column of every result says how many took part. With the paper's protocol and
complete data every participant enters every analysis.

A participant's mean over several conditions (a factor level, conditions 1–3 for the
profiles) is the mean of their cell means, each cell weighted equally.
"""

from __future__ import annotations

from typing import Sequence

import pandas as pd

from .factors import PROFILE_CONDITIONS, Factor
from .tidy import Design

__all__ = [
    "cell_means",
    "complete_participants",
    "participant_means",
    "factor_means",
    "condition_means",
    "profile_means",
]


def cell_means(trials: pd.DataFrame, design: Design) -> pd.DataFrame:
    """Mean of every outcome per participant × condition × expression.

    With the paper's protocol each cell holds exactly one trial; repeated trials are averaged.
    """
    return (
        trials.groupby(["participant", "condition_id", "expression"], sort=True)[design.outcomes].mean().reset_index()
    )


def complete_participants(cells: pd.DataFrame, conditions: Sequence[int]) -> pd.Index:
    """The participants (sorted) with a cell for every condition in ``conditions`` × every
    expression in ``cells``: the participants an analysis of those conditions includes."""
    want = len(set(conditions)) * cells["expression"].nunique()
    sub = cells[cells["condition_id"].isin(conditions)]
    have = sub.drop_duplicates(["participant", "condition_id", "expression"]).groupby("participant").size()
    return have.index[have == want]


def participant_means(
    cells: pd.DataFrame,
    conditions: Sequence[int],
    outcomes: Sequence[str],
    *,
    by_expression: bool,
    complete_in: Sequence[int] | None = None,
) -> pd.DataFrame:
    """Participant (× expression) means of ``outcomes`` over ``conditions``.

    Parameters
    ----------
    cells
        :func:`cell_means` output.
    conditions
        Condition ids to average over (cells weighted equally).
    outcomes
        Outcome columns.
    by_expression
        True: one row per participant × expression; False: per participant (mean over the
        expressions too).
    complete_in
        The analysis's conditions, which decide who is complete (default ``conditions``); a
        two-level factor passes both levels' conditions.

    Returns
    -------
    DataFrame
        Indexed by participant (and expression), sorted; only :func:`complete_participants`.
    """
    who = complete_participants(cells, conditions if complete_in is None else complete_in)
    sub = cells[cells["condition_id"].isin(conditions) & cells["participant"].isin(who)]
    keys = ["participant", "expression"] if by_expression else ["participant"]
    return sub.groupby(keys, sort=True)[list(outcomes)].mean()


def factor_means(
    cells: pd.DataFrame, factor: Factor, outcomes: Sequence[str], *, by_expression: bool
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Level a's and level b's participant (× expression) means of a two-level factor, over
    the participants complete in both levels' conditions (same index, same order)."""
    both = factor.a_conditions + factor.b_conditions
    a = participant_means(cells, factor.a_conditions, outcomes, by_expression=by_expression, complete_in=both)
    b = participant_means(cells, factor.b_conditions, outcomes, by_expression=by_expression, complete_in=both)
    return a, b


def condition_means(
    cells: pd.DataFrame, conditions: Sequence[int], outcomes: Sequence[str], *, by_expression: bool
) -> dict[int, pd.DataFrame]:
    """Condition id → participant (× expression) means in that condition, over the
    participants complete in all ``conditions`` (e.g. the four cells of the 2 × 2)."""
    return {
        c: participant_means(cells, (c,), outcomes, by_expression=by_expression, complete_in=conditions)
        for c in conditions
    }


def profile_means(cells: pd.DataFrame, outcomes: Sequence[str]) -> pd.DataFrame:
    """Participant × expression means over the profile conditions 1, 2, 3 (section 3.2)."""
    return participant_means(cells, PROFILE_CONDITIONS, outcomes, by_expression=True)
