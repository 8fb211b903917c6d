"""Modules generated from Lagrangians by :mod:`hopsim.mechanics.generate`;
regenerate them rather than editing (a test diffs them against the generator)."""
