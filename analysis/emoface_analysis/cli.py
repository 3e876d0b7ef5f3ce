"""Command line: ``emoface-analysis report|validate|export|simulate|power``.

Progress goes to stderr; results to files (report) or stdout (power, validate).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from . import __version__

__all__ = ["main"]


def _progress(quiet: bool):
    t0 = time.monotonic()

    def say(msg: str) -> None:
        if not quiet:
            print(f"[{time.monotonic() - t0:6.1f}s] {msg}", file=sys.stderr, flush=True)

    return say


def _cmd_report(a) -> int:
    from .io import load_inputs
    from .report import write_report
    from .tidy import trials_frame

    say = _progress(a.quiet)
    docs = load_inputs(a.inputs, progress=say, protocols=a.protocol)
    trials, design = trials_frame(docs, progress=say)
    files = write_report(trials, design, a.out, inputs=[str(i) for i in a.inputs], progress=say)
    say(f"done: {Path(a.out) / 'report.html'}")
    for p in files.values():
        print(p)
    return 0


def _cmd_validate(a) -> int:
    from .io import load_inputs

    docs = load_inputs(a.inputs, progress=_progress(a.quiet), protocols=a.protocol)
    print(f"{len(docs)} valid results document(s)")
    return 0


def _cmd_export(a) -> int:
    from .io import load_inputs
    from .psychds import write_psychds

    say = _progress(a.quiet)
    docs = load_inputs(a.inputs, progress=say, protocols=a.protocol)
    written = write_psychds(docs, a.psych_ds, exported_at=a.exported_at)
    say(f"wrote a Psych-DS dataset of {len(docs)} session(s) to {a.psych_ds}")
    for p in written:
        print(p)
    return 0


def _cmd_simulate(a) -> int:
    from .simulate import Effects, simulate_study, write_study

    say = _progress(a.quiet)
    eff = Effects(
        intensity=a.intensity,
        morphology=a.morphology,
        view=a.view,
        distance=a.distance,
        trait_correlation=a.trait_correlation,
    )
    docs = simulate_study(a.n, eff, seed=a.seed, detail=not a.compact)
    paths = write_study(docs, a.out, export=a.export)
    say(f"wrote {a.n} simulated participant(s) ({eff}) to {a.out}")
    if not a.export:
        print(f"{len(paths)} files in {a.out}")
    return 0


def _cmd_power(a) -> int:
    from . import power as P

    if a.from_data:
        from .io import load_inputs
        from .pipeline import run_all
        from .tidy import trials_frame

        say = _progress(a.quiet)
        trials, design = trials_frame(load_inputs(a.from_data, progress=say), progress=say)
        obs = P.observed_effects(run_all(trials, design, progress=say).tables)
        rows = []
        for eff, D2 in obs["multivariate_D2"].items():
            rows.append(
                {
                    "test": "hotelling",
                    "effect": eff,
                    "D2": D2,
                    "n": P.hotelling_n(D2, 13, a.alpha, a.power) if D2 > 0 else None,  # None: no effect seen
                }
            )
        for e, dz in obs["table2_dz"].items():
            rows.append(
                {
                    "test": "paired-t",
                    "effect": f"table2 {e}",
                    "d": dz,
                    "n": P.paired_t_n(dz, a.alpha, a.power) if dz != 0 else None,
                }
            )
        out = {
            "alpha": a.alpha,
            "power": a.power,
            "method": "noncentral t / F; observed effects bias-corrected (D²: unbiased from T²; d_z: Hedges' J)",
            "observed": rows,
        }
        if a.json:
            print(json.dumps(out, indent=1))
        else:
            print(
                f"participants needed for power {a.power} at alpha {a.alpha}, with the effects observed in the data "
                "(bias-corrected; n = None: no effect left after the correction):"
            )
            for r in rows:
                size = f"D²={r['D2']:.3f}" if "D2" in r else f"d={r['d']:.3f}"
                print(f"  {r['test']:9s} {r['effect']:24s} {size:12s} n = {r['n']}")
        return 0
    if a.test == "paired-t":
        if a.d is None:
            raise SystemExit("power --test paired-t needs --d (Cohen's d of the differences)")
        n = P.paired_t_n(a.d, a.alpha, a.power)
        detail = {"d": a.d}
    elif a.test == "hotelling":
        if a.D2 is None:
            raise SystemExit("power --test hotelling needs --D2 (squared Mahalanobis distance)")
        n = P.hotelling_n(a.D2, a.p, a.alpha, a.power)
        detail = {"D2": a.D2, "p": a.p}
    else:
        if a.eta2 is None:
            raise SystemExit("power --test rm-anova needs --eta2 (partial eta squared)")
        n = P.rm_anova_n(a.eta2, a.levels, a.corr, a.epsilon, a.alpha, a.power)
        detail = {"eta2": a.eta2, "levels": a.levels, "corr": a.corr, "epsilon": a.epsilon}
    out = {"test": a.test, **detail, "alpha": a.alpha, "power": a.power, "n": n, "method": "noncentral t / F"}
    if a.json:
        print(json.dumps(out))
    else:
        print(f"{a.test} {detail}: {n} participants for power {a.power} at alpha {a.alpha}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="emoface-analysis", description="The paper's statistics, tables and figures from emoface results JSON."
    )
    ap.add_argument("--version", action="version", version=f"emoface-analysis {__version__}")
    sub = ap.add_subparsers(dest="cmd", required=True)

    r = sub.add_parser("report", help="write report.md/.html, stats.json, CSVs and figures")
    r.add_argument(
        "inputs",
        nargs="+",
        help="results files, folders of them, server exports, or jsPsych data (JSON, CSV, JATOS .txt/.zip/.jrzip)",
    )
    r.add_argument("--out", required=True, help="output folder (created)")
    r.add_argument("--protocol", action="append", default=[], help="a protocol file jsPsych data may name")
    r.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")
    r.set_defaults(fn=_cmd_report)

    v = sub.add_parser("validate", help="validate inputs against the results schema")
    v.add_argument("inputs", nargs="+")
    v.add_argument("--protocol", action="append", default=[], help="a protocol file jsPsych data may name")
    v.add_argument("-q", "--quiet", action="store_true")
    v.set_defaults(fn=_cmd_validate)

    x = sub.add_parser("export", help="write the inputs as a Psych-DS dataset (the server's export.psychds.zip)")
    x.add_argument("inputs", nargs="+", help="results files, folders, server exports or jsPsych data")
    x.add_argument(
        "--psych-ds", required=True, metavar="OUT", help="output folder, or a .zip (one dataset folder inside)"
    )
    x.add_argument("--exported-at", help="ISO time recorded as the export's (default now)")
    x.add_argument("--protocol", action="append", default=[], help="a protocol file jsPsych data may name")
    x.add_argument("-q", "--quiet", action="store_true")
    x.set_defaults(fn=_cmd_export)

    s = sub.add_parser("simulate", help="write synthetic participants' results documents")
    s.add_argument("--n", type=int, default=19, help="participants (default 19, as in the paper)")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument(
        "--intensity", type=float, default=0.35, help="proportional drop of ratings at low gain (default 0.35)"
    )
    s.add_argument("--morphology", type=float, default=0.0, help="proportional rise for the female head")
    s.add_argument("--view", type=float, default=0.0, help="proportional drop in the lateral view")
    s.add_argument("--distance", type=float, default=0.0, help="proportional drop at 3 m")
    s.add_argument("--trait-correlation", type=float, default=0.5, help="naturalness trait vs rating bias")
    s.add_argument("--export", action="store_true", help="write one server-export file (--out is a file)")
    s.add_argument("--compact", action="store_true", help="leave out optional per-show fields")
    s.add_argument("--out", required=True)
    s.add_argument("-q", "--quiet", action="store_true")
    s.set_defaults(fn=_cmd_simulate)

    p = sub.add_parser("power", help="participants needed for an effect (alpha .05, power .8 by default)")
    p.add_argument("--test", choices=["paired-t", "hotelling", "rm-anova"], default="paired-t")
    p.add_argument("--d", type=float, help="paired-t: Cohen's d of the differences (d_z)")
    p.add_argument("--D2", type=float, help="hotelling: squared Mahalanobis distance of the mean difference")
    p.add_argument("--p", type=int, default=13, help="hotelling: number of outcomes (default 13)")
    p.add_argument("--eta2", type=float, help="rm-anova: partial eta squared")
    p.add_argument("--levels", type=int, default=10, help="rm-anova: levels (default 10 expressions)")
    p.add_argument("--corr", type=float, default=0.5, help="rm-anova: correlation between levels")
    p.add_argument("--epsilon", type=float, default=1.0, help="rm-anova: sphericity epsilon")
    p.add_argument("--alpha", type=float, default=0.05)
    p.add_argument("--power", type=float, default=0.8)
    p.add_argument("--from-data", nargs="+", metavar="INPUT", help="use the effects observed in these results")
    p.add_argument("--json", action="store_true")
    p.add_argument("-q", "--quiet", action="store_true")
    p.set_defaults(fn=_cmd_power)
    return ap


def main(argv: list[str] | None = None) -> int:
    from .io import InputError

    a = build_parser().parse_args(argv)
    try:
        return a.fn(a)
    except InputError as e:
        print(f"emoface-analysis: invalid input: {e}", file=sys.stderr)
        return 2
    except (ValueError, FileNotFoundError) as e:
        print(f"emoface-analysis: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
