"""The reproduction of the paper: its numbers (registry), the lost Table 1 (reconstruction, calibration),
the report and the figures.

The book's chapters call this layer; it calls the wheelset and, through it,
the generic numerics.  ``numbers`` says how each registry entry is computed.
"""
from .numbers import (COMPUTATIONS, FIG7A, SECTION51_MAX_AMPLITUDE, SECTION51_SPEEDS_KMH, SECTION52_BOX, chapter_ids,
                      codim2_point, compute, cycles_at, paper_branch, paper_curve, paper_hopf, paper_model, parameter_set,
                      report_rows, special_point, verify, verify_chapter)

__all__ = ["COMPUTATIONS", "FIG7A", "SECTION51_MAX_AMPLITUDE", "SECTION51_SPEEDS_KMH", "SECTION52_BOX", "chapter_ids",
           "codim2_point", "compute", "cycles_at", "paper_branch", "paper_curve", "paper_hopf", "paper_model", "parameter_set",
           "report_rows", "special_point", "verify", "verify_chapter"]
