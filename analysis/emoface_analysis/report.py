"""The report: report.md, report.html, stats.json, the tidy CSVs and the figures.

Its statistics and sections are the registry's (:data:`~.registry.ANALYSES`), in order.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
import pandas as pd

from . import __version__
from .factors import FACTORS
from .figures import REPORT_FIGURES, save_all
from .markup import CSS, Doc
from .pipeline import Results, run_all, to_jsonable
from .tidy import Design, long_frame

__all__ = ["STATS_SCHEMA", "write_report", "stats_document", "report_document"]

STATS_SCHEMA = "emoface-analysis-stats/1"


def _agreement_text(t: dict[str, pd.DataFrame]) -> str:
    n = agree = 0
    for df in t.values():
        if "agrees" in df.columns:
            v = [a for a in df["agrees"] if isinstance(a, (bool, np.bool_))]
            n += len(v)
            agree += sum(bool(a) for a in v)
    return (
        f"Agreement with the paper: of the {n} results for which the paper gives a p value, {agree} fall on the "
        "same side of .05 as ours (column agrees)."
    )


def stats_document(results: Results, inputs: Sequence[str], figures: dict[str, str]) -> dict[str, Any]:
    """stats.json as a dict: ``schema``, ``version``, ``inputs``, ``n_participants``,
    ``n_trials``, ``directions``, one key per analysis of ``results`` and ``figures``."""
    doc: dict[str, Any] = {
        "schema": STATS_SCHEMA,
        "version": __version__,
        "inputs": list(inputs),
        "n_participants": results.n_participants,
        "n_trials": results.n_trials,
        "directions": {
            k: {"a": f.a, "b": f.b, "a_conditions": list(f.a_conditions), "b_conditions": list(f.b_conditions)}
            for k, f in FACTORS.items()
        },
    }
    for a in results.analyses:
        rows = to_jsonable(results.tables[a.key])
        doc[a.key] = rows[0] if a.one_row else rows
    doc["figures"] = figures
    return doc


def report_document(results: Results, design: Design, figures: dict[str, str]) -> Doc:
    """The report's text: the opening paragraphs, one section per analysis that has one, the
    figures (``figures``: stem → file name, as :func:`~.figures.save_all` returns)."""
    d = Doc()
    d.h(1, "emoface analysis report")
    d.p(
        f"{results.n_participants} participants, {results.n_trials} trials (practice trials excluded). Ratings "
        f"rescaled to 0–1 ((rating − 1) / {design.points - 1}). Analyses of Broekens, Qu & Brinkman, section 3; the "
        "paper's published values (n = 19) are in the paper_* columns where the paper gives them. Differences and t "
        "are level a − level b: morphology female − male, view frontal − lateral, distance 1 m − 3 m, intensity "
        "low − high."
    )
    d.p(
        "Files: stats.json (every statistic), trials.csv (one row per trial), trials-long.csv (one row per trial × outcome)."
    )
    d.p(_agreement_text(results.tables))
    for a in results.analyses:
        if a.section is not None:
            d.h(2, a.section.title, a.section.anchor)
            a.section.render(d, results.tables[a.key])
    d.h(2, "Figures", "figures")
    for stem, (_fn, cap) in REPORT_FIGURES.items():
        d.fig(figures[stem], cap)
    return d


def write_report(
    trials: pd.DataFrame,
    design: Design,
    out_dir: str | Path,
    inputs: Sequence[str] = (),
    progress: Callable[[str], None] | None = None,
) -> dict[str, Path]:
    """Compute everything and write the report files into ``out_dir``.

    Returns
    -------
    dict
        name → path of report.md, report.html, stats.json, trials.csv, trials-long.csv.
    """
    say = progress or (lambda _m: None)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    results = run_all(trials, design, progress=say)
    say("figures")
    figs = save_all(results.cells, out, progress=say)

    say("tidy CSVs")
    trials.to_csv(out / "trials.csv", index=False)
    long_frame(trials, design).to_csv(out / "trials-long.csv", index=False)

    say("stats.json")
    (out / "stats.json").write_text(
        json.dumps(stats_document(results, inputs, figs), indent=1, allow_nan=False) + "\n", encoding="utf-8"
    )

    say("report.md, report.html")
    d = report_document(results, design, figs)
    (out / "report.md").write_text("\n".join(d.md), encoding="utf-8")
    page = (
        "<!doctype html><html lang=en><head><meta charset=utf-8><title>emoface analysis report</title>"
        f"<style>{CSS}</style></head><body>\n" + "\n".join(d.html) + "\n</body></html>\n"
    )
    (out / "report.html").write_text(page, encoding="utf-8")
    return {
        "report.md": out / "report.md",
        "report.html": out / "report.html",
        "stats.json": out / "stats.json",
        "trials.csv": out / "trials.csv",
        "trials-long.csv": out / "trials-long.csv",
    }
