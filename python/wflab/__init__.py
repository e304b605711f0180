"""wflab's Python side: plots.py (figures from wflab's output folders)."""
