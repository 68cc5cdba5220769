"""The reproduction of the paper: its numbers (registry), the lost Table 1 (reconstruction), the report and the figures.

The book's chapters call this layer; it calls the wheelset and, through it,
the generic numerics.  ``numbers`` says how each registry entry is computed.
"""
from .numbers import (COMPUTATIONS, SECTION51_MAX_AMPLITUDE, SECTION51_SPEEDS_KMH, chapter_ids, format_results,
                      paper_branch, paper_hopf, paper_model, report_rows, verify, verify_chapter)

__all__ = ["COMPUTATIONS", "SECTION51_MAX_AMPLITUDE", "SECTION51_SPEEDS_KMH", "chapter_ids", "format_results",
           "paper_branch", "paper_hopf", "paper_model", "report_rows", "verify", "verify_chapter"]
