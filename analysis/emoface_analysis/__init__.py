"""emoface-analysis: the statistics, tables and figures of Broekens, Qu & Brinkman (section 3)
from emoface results JSON.

Typical use::

    from emoface_analysis import load_inputs, trials_frame, cell_means, table3, run_all
    docs = load_inputs(["data/results/"])
    trials, design = trials_frame(docs)
    cells = cell_means(trials, design)
    table3(cells, design)            # one analysis
    run_all(trials, design).tables   # every analysis of the registry, with the paper's values

Modules: :mod:`.factors` (factors, conditions), :mod:`.means` (cell and participant means, the
complete-case rule), :mod:`.multivariate`, :mod:`.univariate`, :mod:`.tables` (one function per
analysis), :mod:`.registry` (the list of analyses that drives everything), :mod:`.pipeline`,
:mod:`.report`, :mod:`.figures`.
"""

from .factors import DI_CELLS, FACTORS, PROFILE_CONDITIONS, Factor, check_paper_design
from .io import InputError, load_inputs, validate_document
from .means import (
    cell_means,
    complete_participants,
    condition_means,
    factor_means,
    participant_means,
    profile_means,
)
from .identity import IDENTITY_FACTORS, identity_tests
from .multivariate import hotelling_one_sample, multivariate_tests
from .paper import PaperColumns, paper_significant, paper_values, with_paper_values
from .pipeline import Results, run_all
from .registry import ANALYSES, Analysis, Context, Section, register, stats_keys, unregister
from .simulate import Effects, simulate_study
from .stattools import paired_t
from .tables import (
    PAIRWISE_OUTCOMES,
    correlation,
    expression_pairwise,
    expression_pairwise_summary,
    table2,
    table3,
    table4,
    uniqueness,
    uniqueness_summary,
)
from .tidy import long_frame, trials_frame
from .univariate import expression_interactions, factorial_effects, main_effects, paired_tests

__version__ = "0.1.0"

__all__ = [
    "ANALYSES",
    "Analysis",
    "Context",
    "DI_CELLS",
    "Effects",
    "FACTORS",
    "Factor",
    "IDENTITY_FACTORS",
    "InputError",
    "PAIRWISE_OUTCOMES",
    "PROFILE_CONDITIONS",
    "PaperColumns",
    "Results",
    "Section",
    "cell_means",
    "check_paper_design",
    "complete_participants",
    "condition_means",
    "correlation",
    "expression_interactions",
    "expression_pairwise",
    "expression_pairwise_summary",
    "factor_means",
    "factorial_effects",
    "hotelling_one_sample",
    "identity_tests",
    "load_inputs",
    "long_frame",
    "main_effects",
    "multivariate_tests",
    "paired_t",
    "paired_tests",
    "paper_significant",
    "paper_values",
    "participant_means",
    "profile_means",
    "register",
    "run_all",
    "simulate_study",
    "stats_keys",
    "table2",
    "table3",
    "table4",
    "trials_frame",
    "uniqueness",
    "uniqueness_summary",
    "unregister",
    "validate_document",
    "with_paper_values",
]
