"""The report: report.md, report.html, stats.json, the tidy CSVs and the figures."""

from __future__ import annotations

import html
import json
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
import pandas as pd

from . import __version__
from .analyses import FACTORS, cell_means
from .figures import REPORT_FIGURES, save_all
from .pipeline import Results, run_all, to_jsonable
from .tidy import Design, long_frame

__all__ = ["STATS_SCHEMA", "write_report", "stats_document"]

STATS_SCHEMA = "emoface-analysis-stats/1"

#: stats.json keys, in order, with what each holds (documented in docs/analysis.md).
STATS_KEYS = {
    "multivariate": "Hotelling T² tests of morphology, view, distance, intensity, distance:intensity",
    "main_effects": "univariate F(1, n−1) of morphology and view per outcome",
    "factorial_effects": "univariate distance, intensity, distance:intensity per outcome",
    "interactions": "factor × expression per outcome, Greenhouse–Geisser",
    "paired_tests": "paired t (level a − level b) per factor, expression and outcome",
    "table2": "Table 2: target intensity low vs high per expression",
    "table3": "Table 3: expression effect per outcome, Greenhouse–Geisser",
    "table4": "Table 4: average, target intensity and quality per expression",
    "uniqueness": "target label vs every other label, paired t per expression",
    "uniqueness_summary": "per expression: smallest t, largest p, labels not significantly below the target",
    "expression_pairwise": "paired t between every two expressions on naturalness, target intensity, nrShows",
    "expression_pairwise_summary": "per outcome and expression: the expressions it differs from at p < .05",
    "correlation": "Pearson r of mean naturalness and mean target intensity across participants",
}


def _fmt_p(v: Any) -> str:
    if isinstance(v, str):
        return v
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return ""
    return "<.001" if v < 0.001 else f"{v:.3f}"


def _blank(v: Any) -> bool:
    return v is None or (isinstance(v, float) and not np.isfinite(v))


def _fmt_num(v: Any, digits: int) -> str:
    if _blank(v):
        return ""
    return f"{v:.{digits}f}" if isinstance(v, (int, float)) else str(v)


def _fmt_typed(v: Any) -> str:
    """A published value as typed in the paper (no re-rounding)."""
    if _blank(v):
        return ""
    return f"{v:g}" if isinstance(v, (int, float)) else str(v)


def _display(df: pd.DataFrame, cols: Sequence[str] | None = None, rename: dict[str, str] | None = None) -> pd.DataFrame:
    """Numbers to text for the report: 3 decimals (2 for df), p as .xxx or <.001, blanks for NaN,
    the paper's values as typed."""
    d = df[list(cols)] if cols else df
    out = pd.DataFrame(index=d.index)
    for c in d.columns:
        s = d[c]
        is_p = c in ("p", "paper_p", "max_p") or c.startswith("p_")
        if c.startswith("paper_") and not is_p:
            out[c] = s.map(_fmt_typed)
        elif is_p:
            out[c] = s.map(_fmt_p)
        elif c in ("n", "df", "df1", "df2") and pd.api.types.is_integer_dtype(s):
            out[c] = s.astype(str)
        elif pd.api.types.is_float_dtype(s) or s.map(lambda v: isinstance(v, float)).any():
            digits = 2 if c.startswith("df") or c.endswith("_df") or "df" in c.split("_") else 3
            out[c] = [_fmt_num(v, digits) for v in s]
        else:
            out[c] = s.map(
                lambda v: (
                    ""
                    if v is None
                    else ({True: "yes", False: "no"}[bool(v)] if isinstance(v, (bool, np.bool_)) else str(v))
                )
            )
    if rename:
        out = out.rename(columns=rename)
    return out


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


class _Doc:
    """Builds the Markdown and the HTML from the same sections."""

    def __init__(self):
        self.md: list[str] = []
        self.html: list[str] = []

    def h(self, level: int, text: str, anchor: str | None = None):
        self.md.append(f"{'#' * level} {text}\n")
        a = f' id="{anchor}"' if anchor else ""
        self.html.append(f"<h{level}{a}>{html.escape(text)}</h{level}>")

    def p(self, text: str):
        self.md.append(text + "\n")
        self.html.append(f"<p>{html.escape(text)}</p>")

    def table(self, df: pd.DataFrame):
        self.md.append(df.to_markdown(index=False, disable_numparse=True) + "\n")
        self.html.append(df.to_html(index=False, escape=True, border=0, classes="t"))

    def fig(self, file: str, caption: str):
        self.md.append(f"![{caption}]({file})\n\n*{caption}*\n")
        self.html.append(
            f'<figure><img src="{html.escape(file)}" alt="{html.escape(caption)}"><figcaption>{html.escape(caption)}</figcaption></figure>'
        )


_CSS = """body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
table.t{border-collapse:collapse;font-size:13px;margin:.5em 0 1.5em}table.t td,table.t th{padding:2px 8px;
border-bottom:1px solid #ddd;text-align:right}table.t th{background:#f4f4f4}table.t td:first-child,
table.t th:first-child{text-align:left}img{max-width:100%}figure{margin:1em 0 2em}figcaption{font-size:13px;color:#555}
p{line-height:1.45}"""


def stats_document(results: Results, inputs: Sequence[str], figures: dict[str, str]) -> dict[str, Any]:
    """stats.json as a dict: ``schema``, ``version``, ``inputs``, ``n_participants``,
    ``n_trials``, ``directions``, one key per :data:`STATS_KEYS` and ``figures``."""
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
    for k in STATS_KEYS:
        rows = to_jsonable(results.tables[k])
        doc[k] = rows[0] if k == "correlation" else rows
    doc["figures"] = figures
    return doc


def _paper_noted(df: pd.DataFrame, paper_cols: Sequence[str]) -> pd.Series:
    m = pd.Series(False, index=df.index)
    for c in paper_cols:
        if c in df:
            m |= df[c].notna()
    return m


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
    cells = cell_means(trials, design)
    say("figures")
    figs = save_all(cells, out, progress=say)
    t = results.tables

    say("tidy CSVs")
    trials.to_csv(out / "trials.csv", index=False)
    long_frame(trials, design).to_csv(out / "trials-long.csv", index=False)

    say("stats.json")
    (out / "stats.json").write_text(
        json.dumps(stats_document(results, inputs, figs), indent=1, allow_nan=False) + "\n", encoding="utf-8"
    )

    say("report.md, report.html")
    d = _Doc()
    n = results.n_participants
    d.h(1, "emoface analysis report")
    d.p(
        f"{n} participants, {results.n_trials} trials (practice trials excluded). Ratings rescaled to 0–1 "
        f"((rating − 1) / {design.points - 1}). Analyses of Broekens, Qu & Brinkman, section 3; the paper's "
        "published values (n = 19) are in the paper_* columns where the paper gives them. Differences and t are "
        "level a − level b: morphology female − male, view frontal − lateral, distance 1 m − 3 m, intensity low − high."
    )
    d.p(
        "Files: stats.json (every statistic), trials.csv (one row per trial), trials-long.csv (one row per trial × outcome)."
    )
    d.p(_agreement_text(t))

    d.h(2, "1. Multivariate tests (Hotelling's T² on the 13 independent outcomes)", "multivariate")
    d.p(
        "Repeated-measures MANOVA on participant means over the ten expressions; for two-level effects this is Hotelling's T² of the contrast scores, F(13, n − 13)."
    )
    d.table(_display(t["multivariate"], ["effect", "T2", "F", "df1", "df2", "p", "n", "paper_F", "paper_p", "agrees"]))

    d.h(2, "2. Univariate main effects: morphology (1 vs 3) and view (1 vs 6)", "main")
    for f in ("morphology", "view"):
        fa = FACTORS[f]
        d.h(3, f"{f}: a = {fa.a}, b = {fa.b}")
        d.table(
            _display(
                t["main_effects"][t["main_effects"]["effect"] == f],
                [
                    "outcome",
                    "mean_a",
                    "mean_b",
                    "F",
                    "df1",
                    "df2",
                    "p",
                    "paper_mean_a",
                    "paper_mean_b",
                    "paper_F",
                    "paper_p",
                    "agrees",
                ],
                {
                    "mean_a": f"mean {fa.a}",
                    "mean_b": f"mean {fa.b}",
                    "paper_mean_a": f"paper_mean {fa.a}",
                    "paper_mean_b": f"paper_mean {fa.b}",
                },
            )
        )

    d.h(2, "3. Distance × intensity (conditions 1, 2, 4, 5), univariate", "factorial")
    for eff in ("distance", "intensity", "distance:intensity"):
        sub = t["factorial_effects"][t["factorial_effects"]["effect"] == eff]
        if eff == "distance:intensity":
            ren = {"mean_a": "low − high at 1 m", "mean_b": "low − high at 3 m"}
        else:
            ren = {"mean_a": f"mean {FACTORS[eff].a}", "mean_b": f"mean {FACTORS[eff].b}"}
        d.h(3, eff)
        d.table(
            _display(sub, ["outcome", "mean_a", "mean_b", "F", "df1", "df2", "p", "paper_F", "paper_p", "agrees"], ren)
        )

    d.h(2, "4. Expression × factor interactions (Greenhouse–Geisser)", "interactions")
    for f in ("morphology", "view", "distance", "intensity"):
        sub = t["interactions"][t["interactions"]["effect"] == f"{f}:expression"]
        d.h(3, f"{f} × expression")
        d.table(
            _display(
                sub,
                [
                    "outcome",
                    "eps",
                    "df1_gg",
                    "df2_gg",
                    "F",
                    "p_gg",
                    "paper_df1_gg",
                    "paper_df2_gg",
                    "paper_F",
                    "paper_p",
                    "agrees",
                ],
                {"df1_gg": "df (GG)", "df2_gg": "error df (GG)", "p_gg": "p (GG)"},
            )
        )

    d.h(2, "5. Paired t-tests per expression", "paired")
    pt = t["paired_tests"]
    keep = (pt["p"] < 0.05) | _paper_noted(pt, ["paper_t", "paper_p", "paper_mean_a"])
    d.p(
        f"The {int(keep.sum())} of {len(pt)} tests with p < .05 or reported in the paper; all are in stats.json (paired_tests). Not corrected for multiple comparisons, as in the paper."
    )
    d.table(
        _display(
            pt[keep],
            [
                "effect",
                "expression",
                "outcome",
                "mean_a",
                "mean_b",
                "t",
                "df",
                "p",
                "paper_mean_a",
                "paper_mean_b",
                "paper_t",
                "paper_p",
                "agrees",
            ],
        )
    )

    d.h(2, "Table 2. Target intensity, low vs high intensity", "table2")
    d.table(
        _display(
            t["table2"],
            ["expression", "low", "high", "t", "df", "p", "paper_low", "paper_high", "paper_t", "paper_p", "agrees"],
        )
    )

    d.h(2, "Table 3. Effect of expression on every outcome (Greenhouse–Geisser), conditions 1–3", "table3")
    d.table(
        _display(
            t["table3"],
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
            ],
        )
    )

    d.h(2, "Table 4. Average and target intensity, and quality", "table4")
    d.p(
        "quality = target / (average × number of labels): the share of all perceived intensity that went to the target label."
    )
    d.table(
        _display(
            t["table4"],
            ["expression", "average", "target", "quality", "paper_average", "paper_target", "paper_quality"],
        )
    )

    d.h(2, "Uniqueness: target label vs every other label", "uniqueness")
    d.p(
        "Per expression, paired t of the target label against each other label (conditions 1–3). not_above: labels the target was not rated significantly higher than."
    )
    d.table(_display(t["uniqueness_summary"], ["expression", "min_t", "max_p", "unique", "not_above", "paper"]))

    d.h(2, "Expressions compared: naturalness, target intensity, nrShows", "pairwise")
    d.p(
        "Paired t between every two expressions (conditions 1–3, no correction, as in the paper; Figs. 5, 6, 9). "
        "Per expression, the expressions it differs from at p < .05; all 135 tests are in stats.json "
        "(expression_pairwise)."
    )
    d.table(
        _display(
            t["expression_pairwise_summary"],
            ["outcome", "expression", "mean", "n_differs", "differs_from", "paper"],
        )
    )

    d.h(2, "Correlation: naturalness and target intensity across participants", "correlation")
    d.table(
        _display(
            t["correlation"],
            ["x", "y", "r", "n", "p", "ci95_low", "ci95_high", "paper_r", "paper_n", "paper_p", "agrees"],
        )
    )

    d.h(2, "Figures", "figures")
    for stem, (_fn, cap) in REPORT_FIGURES.items():
        d.fig(figs[stem], cap)

    md = "\n".join(d.md)
    (out / "report.md").write_text(md, encoding="utf-8")
    page = (
        "<!doctype html><html lang=en><head><meta charset=utf-8><title>emoface analysis report</title>"
        f"<style>{_CSS}</style></head><body>\n" + "\n".join(d.html) + "\n</body></html>\n"
    )
    (out / "report.html").write_text(page, encoding="utf-8")
    return {
        "report.md": out / "report.md",
        "report.html": out / "report.html",
        "stats.json": out / "stats.json",
        "trials.csv": out / "trials.csv",
        "trials-long.csv": out / "trials-long.csv",
    }
