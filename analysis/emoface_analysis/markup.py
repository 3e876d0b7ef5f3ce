"""Markdown and HTML for the report: numbers to text, and a document built as both at once."""

from __future__ import annotations

import html
from typing import Any, Sequence

import numpy as np
import pandas as pd

__all__ = ["Doc", "display", "CSS"]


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


def display(df: pd.DataFrame, cols: Sequence[str] | None = None, rename: dict[str, str] | None = None) -> pd.DataFrame:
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


class Doc:
    """Builds the Markdown (``md``) and the HTML body (``html``) from the same calls."""

    def __init__(self) -> None:
        self.md: list[str] = []
        self.html: list[str] = []

    def h(self, level: int, text: str, anchor: str | None = None) -> None:
        """A heading; ``anchor``: the HTML id."""
        self.md.append(f"{'#' * level} {text}\n")
        a = f' id="{anchor}"' if anchor else ""
        self.html.append(f"<h{level}{a}>{html.escape(text)}</h{level}>")

    def p(self, text: str) -> None:
        """A paragraph of plain text."""
        self.md.append(text + "\n")
        self.html.append(f"<p>{html.escape(text)}</p>")

    def table(self, df: pd.DataFrame) -> None:
        """A table of text cells (see :func:`display`)."""
        self.md.append(df.to_markdown(index=False, disable_numparse=True) + "\n")
        self.html.append(df.to_html(index=False, escape=True, border=0, classes="t"))

    def fig(self, file: str, caption: str) -> None:
        """An image (path relative to the report) with its caption."""
        self.md.append(f"![{caption}]({file})\n\n*{caption}*\n")
        self.html.append(
            f'<figure><img src="{html.escape(file)}" alt="{html.escape(caption)}"><figcaption>{html.escape(caption)}</figcaption></figure>'
        )


#: The report page's stylesheet.
CSS = """body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
table.t{border-collapse:collapse;font-size:13px;margin:.5em 0 1.5em}table.t td,table.t th{padding:2px 8px;
border-bottom:1px solid #ddd;text-align:right}table.t th{background:#f4f4f4}table.t td:first-child,
table.t th:first-child{text-align:left}img{max-width:100%}figure{margin:1em 0 2em}figcaption{font-size:13px;color:#555}
p{line-height:1.45}"""
