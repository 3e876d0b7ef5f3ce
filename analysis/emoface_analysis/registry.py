"""The analysis registry: one list, :data:`ANALYSES`, of every statistic the report computes.

Each :class:`Analysis` names its stats.json key, the function that computes its table, where
the paper's published values for it are (:class:`~.paper.PaperColumns`) and its report section
(:class:`Section`). :func:`~.pipeline.run_all`, the paper comparison, stats.json and the report
all iterate over this list, in its order; nothing else lists the analyses.

Adding a statistic: write ``f(ctx: Context) -> DataFrame`` (usually a one-line wrapper of a
``f(cells, design)`` function) and one entry, here or with :func:`register`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import pandas as pd

from . import sections as S
from .factors import FACTORS
from .identity import identity_tests
from .multivariate import multivariate_tests
from .paper import PaperColumns
from .tables import (
    correlation,
    expression_pairwise,
    expression_pairwise_summary,
    table2,
    table3,
    table4,
    uniqueness,
    uniqueness_summary,
)
from .tidy import Design
from .univariate import expression_interactions, factorial_effects, main_effects, paired_tests

__all__ = ["Context", "Section", "Analysis", "ANALYSES", "RESERVED_KEYS", "register", "unregister", "stats_keys"]


@dataclass(frozen=True)
class Context:
    """What an analysis computes from.

    Attributes
    ----------
    trials
        :func:`~.tidy.trials_frame` output, one row per trial.
    design
        The labels, expressions, outcomes and conditions.
    cells
        :func:`~.means.cell_means` output, one row per participant × condition × expression.
    tables
        The tables of the analyses before this one in the registry, by key (without the
        paper's values), e.g. for a summary of an earlier table.
    """

    trials: pd.DataFrame
    design: Design
    cells: pd.DataFrame
    tables: dict[str, pd.DataFrame]


@dataclass(frozen=True)
class Section:
    """A report section: ``## title`` (HTML id ``anchor``), then ``render(doc, table)``."""

    title: str
    anchor: str
    render: S.Render


@dataclass(frozen=True)
class Analysis:
    """One statistic of the report.

    Attributes
    ----------
    key
        Its stats.json key and ``Results.tables`` key.
    compute
        ``compute(ctx) -> DataFrame``: the tidy result table.
    description
        What the table holds (one line; the progress message and ``stats_keys()``).
    paper
        Where the paper's published values are, or None (the paper gives none).
    section
        Its report section, or None (in stats.json only).
    one_row
        stats.json holds the table's single row as an object instead of a list of rows.
    """

    key: str
    compute: Callable[[Context], pd.DataFrame]
    description: str
    paper: PaperColumns | None = None
    section: Section | None = None
    one_row: bool = False


def _per_factor(fn, factors: tuple[str, ...]) -> Callable[[Context], pd.DataFrame]:
    return lambda c: pd.concat([fn(c.cells, c.design, f) for f in factors], ignore_index=True)


_FOUR = tuple(FACTORS)  # morphology, view, distance, intensity
_MAIN = PaperColumns("main_effects", ("effect", "outcome"), ("mean_a", "mean_b", "F", "p"))

#: Every analysis, in stats.json and report order.
ANALYSES: list[Analysis] = [
    Analysis(
        "multivariate",
        lambda c: multivariate_tests(c.cells, c.design),
        "Hotelling T² tests of morphology, view, distance, intensity, distance:intensity",
        PaperColumns("multivariate", ("effect",), ("F", "df1", "df2", "p")),
        Section(
            "1. Multivariate tests (Hotelling's T² on the 13 independent outcomes)",
            "multivariate",
            S.table(
                ["effect", "T2", "F", "df1", "df2", "p", "n", "paper_F", "paper_p", "agrees"],
                "Repeated-measures MANOVA on participant means over the ten expressions; for two-level effects this "
                "is Hotelling's T² of the contrast scores, F(13, n − 13).",
            ),
        ),
    ),
    Analysis(
        "identity",
        lambda c: identity_tests(c.trials, c.design),
        "Hotelling T² tests of the catalogue head shown: head, sex, age, ancestry (protocols that sample heads)",
        None,
        Section(
            "1b. Identity: the catalogue head shown (Hotelling's T² on the 13 independent outcomes)",
            "identity",
            S.identity,
        ),
    ),
    Analysis(
        "main_effects",
        _per_factor(main_effects, ("morphology", "view")),
        "univariate F(1, n−1) of morphology and view per outcome",
        _MAIN,
        Section("2. Univariate main effects: morphology (1 vs 3) and view (1 vs 6)", "main", S.main_effects),
    ),
    Analysis(
        "factorial_effects",
        lambda c: factorial_effects(c.cells, c.design),
        "univariate distance, intensity, distance:intensity per outcome",
        _MAIN,
        Section("3. Distance × intensity (conditions 1, 2, 4, 5), univariate", "factorial", S.factorial_effects),
    ),
    Analysis(
        "interactions",
        _per_factor(expression_interactions, _FOUR),
        "factor × expression per outcome, Greenhouse–Geisser",
        PaperColumns("interactions", ("effect", "outcome"), ("df1_gg", "df2_gg", "F", "p")),
        Section("4. Expression × factor interactions (Greenhouse–Geisser)", "interactions", S.interactions),
    ),
    Analysis(
        "paired_tests",
        _per_factor(paired_tests, _FOUR),
        "paired t (level a − level b) per factor, expression and outcome",
        PaperColumns("paired_tests", ("effect", "expression", "outcome"), ("mean_a", "mean_b", "t", "p")),
        Section("5. Paired t-tests per expression", "paired", S.paired_tests),
    ),
    Analysis(
        "table2",
        lambda c: table2(c.cells, c.design),
        "Table 2: target intensity low vs high per expression",
        PaperColumns("table2", ("expression",), ("low", "high", "t", "p")),
        Section(
            "Table 2. Target intensity, low vs high intensity",
            "table2",
            S.table(
                ["expression", "low", "high", "t", "df", "p", "paper_low", "paper_high", "paper_t", "paper_p", "agrees"]
            ),
        ),
    ),
    Analysis(
        "table3",
        lambda c: table3(c.cells, c.design),
        "Table 3: expression effect per outcome, Greenhouse–Geisser",
        PaperColumns("table3", ("outcome",), ("df", "error_df", "F", "p")),
        Section(
            "Table 3. Effect of expression on every outcome (Greenhouse–Geisser), conditions 1–3",
            "table3",
            S.table(
                [
                    "outcome",
                    "eps",
                    "df",
                    "error_df",
                    "F",
                    "p",
                    "paper_df",
                    "paper_error_df",
                    "paper_F",
                    "paper_p",
                    "agrees",
                ]
            ),
        ),
    ),
    Analysis(
        "table4",
        lambda c: table4(c.cells, c.design),
        "Table 4: average, target intensity and quality per expression",
        PaperColumns("table4", ("expression",), ("average", "target", "quality")),
        Section(
            "Table 4. Average and target intensity, and quality",
            "table4",
            S.table(
                ["expression", "average", "target", "quality", "paper_average", "paper_target", "paper_quality"],
                "quality = target / (average × number of labels): the share of all perceived intensity that went to "
                "the target label.",
            ),
        ),
    ),
    Analysis(
        "uniqueness",
        lambda c: uniqueness(c.cells, c.design),
        "target label vs every other label, paired t per expression",
    ),
    Analysis(
        "uniqueness_summary",
        lambda c: uniqueness_summary(c.tables["uniqueness"]),
        "per expression: smallest t, largest p, labels not significantly below the target",
        PaperColumns("uniqueness", ("expression",), None),
        Section(
            "Uniqueness: target label vs every other label",
            "uniqueness",
            S.table(
                ["expression", "min_t", "max_p", "unique", "not_above", "paper"],
                "Per expression, paired t of the target label against each other label (conditions 1–3). not_above: "
                "labels the target was not rated significantly higher than.",
            ),
        ),
    ),
    Analysis(
        "expression_pairwise",
        lambda c: expression_pairwise(c.cells, c.design),
        "paired t between every two expressions on naturalness, target intensity, nrShows",
    ),
    Analysis(
        "expression_pairwise_summary",
        lambda c: expression_pairwise_summary(c.tables["expression_pairwise"]),
        "per outcome and expression: the expressions it differs from at p < .05",
        PaperColumns("expression_pairwise", ("outcome", "expression"), None),
        Section(
            "Expressions compared: naturalness, target intensity, nrShows",
            "pairwise",
            S.table(
                ["outcome", "expression", "mean", "n_differs", "differs_from", "paper"],
                "Paired t between every two expressions (conditions 1–3, no correction, as in the paper; Figs. 5, 6, "
                "9). Per expression, the expressions it differs from at p < .05; all 135 tests are in stats.json "
                "(expression_pairwise).",
            ),
        ),
    ),
    Analysis(
        "correlation",
        lambda c: correlation(c.cells, c.design),
        "Pearson r of mean naturalness and mean target intensity across participants",
        PaperColumns("correlation", (), ("r", "n", "p")),
        Section(
            "Correlation: naturalness and target intensity across participants",
            "correlation",
            S.table(["x", "y", "r", "n", "p", "ci95_low", "ci95_high", "paper_r", "paper_n", "paper_p", "agrees"]),
        ),
        one_row=True,
    ),
]

#: stats.json keys that are not analyses (an analysis may not use them).
RESERVED_KEYS = ("schema", "version", "inputs", "n_participants", "n_trials", "directions", "figures")


def register(analysis: Analysis, *, after: str | None = None) -> Analysis:
    """Add ``analysis`` to :data:`ANALYSES`: at the end, or right after the analysis ``after``.

    Raises ValueError when its key is taken (by an analysis or :data:`RESERVED_KEYS`) or
    ``after`` is no registered key. Returns ``analysis``.
    """
    keys = [a.key for a in ANALYSES]
    if analysis.key in keys or analysis.key in RESERVED_KEYS:
        raise ValueError(f"analysis key {analysis.key!r} is taken; registered: {keys}, reserved: {list(RESERVED_KEYS)}")
    if after is None:
        ANALYSES.append(analysis)
    elif after in keys:
        ANALYSES.insert(keys.index(after) + 1, analysis)
    else:
        raise ValueError(f"after={after!r} is no registered analysis; registered: {keys}")
    return analysis


def unregister(key: str) -> Analysis:
    """Remove the analysis ``key`` from :data:`ANALYSES` and return it (KeyError naming the
    registered keys when there is none)."""
    for i, a in enumerate(ANALYSES):
        if a.key == key:
            return ANALYSES.pop(i)
    raise KeyError(f"no analysis {key!r}; registered: {[a.key for a in ANALYSES]}")


def stats_keys() -> dict[str, str]:
    """stats.json's analysis keys, in order, with what each holds (documented in docs/analysis.md)."""
    return {a.key: a.description for a in ANALYSES}
