"""Figures for people: matplotlib, never in a hot path. One module per kind of figure."""
