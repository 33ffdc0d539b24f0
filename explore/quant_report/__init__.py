# SPDX-License-Identifier: MIT
"""Quantisation-error report (``octofuzz report quant``): tables, figures, one HTML page.

- :mod:`octofuzz.explore.quant_report.field` -- the error field over two inputs (heatmaps,
surfaces);
- :mod:`octofuzz.explore.quant_report.hopfield_check` -- Hopfield integer vs float over every input;
- :mod:`octofuzz.explore.quant_report.figures` -- the PNGs (also the sweep's Pareto plot);
- :mod:`octofuzz.explore.quant_report.report` -- measure everything, write the files;
- :mod:`octofuzz.explore.quant_report.page` -- HTML and Markdown rendering.

The error statistics are those of :func:`octofuzz.golden.fixed.quant.quant_errors` (``octofuzz
quant``).
"""

from octofuzz.explore.quant_report.report import (
    QuantReportData,
    build_quant_report,
    write_quant_report,
)

__all__ = ["QuantReportData", "build_quant_report", "write_quant_report"]
