"""Stored results: the gait atlas (families of periodic gaits on disk)."""

from .atlas import DEFAULT_ROOT, Atlas, derive, derive_point, family_from_table, family_table

__all__ = ["DEFAULT_ROOT", "Atlas", "derive", "derive_point", "family_from_table", "family_table"]
