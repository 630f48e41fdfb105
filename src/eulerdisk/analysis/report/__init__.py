"""``eulerdisk reproduce``: run the paper's cases, redraw its figures 3-11, test its claims.

Villanueva & Epstein, *Vibrations of Euler's disk*, Phys. Rev. E 71, 066609 (2005). The claims
are those of docs/model.md sec. 10, split as in the issue into eight measurable ones. Each is
tested by a stated estimator and gets a verdict (``reproduced``, ``partly``, ``not reproduced``)
by a stated rule; the numbers go to ``claims.json`` and are printed, with 4 significant digits,
in ``report.md`` and the self-contained ``report.html`` (figures, sound and animation inline).

Nothing here is tuned to agree with the paper: the runs are the presets as they are, the
thresholds are round numbers read from the paper's words ("tracks" = within 5 %, "roughly
circular" = RMS deviation within 5 % of the radius, ...), and where the model disagrees the
report says so.

The rooms of this package:

- ``cases``: the runs (the paper's three cases and two more), as data;
- ``claim``: the :class:`Claim` every claim fills, the verdict rule, the registry :data:`CLAIMS`;
- ``measure``: measurements several claims and figures share (:func:`analyse`);
- ``claims``: the claims, one function each, named by what it claims;
- ``figures``: the paper's figures redrawn, one drawer per claim's figures, the energy budget;
- ``writers``: report.md, report.html and the JSON of claims.json;
- ``pipeline``: :func:`reproduce`, which runs the stages in order.
"""

from __future__ import annotations

from eulerdisk.analysis.report import claims
from eulerdisk.analysis.report.cases import Case, cases, run_cases
from eulerdisk.analysis.report.claim import (
    CLAIMS,
    GENERAL_RULE,
    NOT_REPRODUCED,
    NUMBER_FORMAT,
    PARTLY,
    REPRODUCED,
    VERDICTS,
    Claim,
    Metric,
    fmt,
    register,
    verdict_from,
)
from eulerdisk.analysis.report.figures import PAPER_FIGURES
from eulerdisk.analysis.report.measure import Analysis, analyse
from eulerdisk.analysis.report.pipeline import check_out_dir, reproduce

__all__ = ["reproduce", "check_out_dir", "cases", "run_cases", "analyse", "Case", "Analysis", "Claim", "Metric",
           "CLAIMS", "register", "verdict_from", "fmt", "claims", "VERDICTS", "REPRODUCED", "PARTLY",
           "NOT_REPRODUCED", "GENERAL_RULE", "NUMBER_FORMAT", "PAPER_FIGURES"]
