"""Names of the files a design run writes and the cross-check's tolerance.

Shared by the writer and the report.
"""

from __future__ import annotations

PARETO_CSV = "pareto.csv"
FRONT_PNG = "front.png"
REPORT_NAME = "report.md"
#: Name pattern of the per-design folders (design_00, design_01, ...; more digits past 100 designs).
DESIGN_FOLDER_PATTERN = r"design_[0-9]+"
PARAMS_NAME = "params.yaml"
#: Largest relative force difference accepted between the hand and the Pinocchio model.
CROSSCHECK_RTOL = 1e-9
