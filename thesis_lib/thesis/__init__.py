"""The thesis itself as data: its transcribed tables (:mod:`.tables`) and the comparison of
regenerated results with them (:mod:`.compare`)."""

from .tables import ThesisRow, ThesisTable, ThesisTableError, load_tables

__all__ = ["ThesisRow", "ThesisTable", "ThesisTableError", "load_tables"]
