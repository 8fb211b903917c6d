"""Command-line ``NAME=VALUE`` arguments, one parser for every subcommand."""

from __future__ import annotations

from .params import ParameterError


def assignment(text: str, option: str) -> tuple[str, str]:
    """``"name=value"`` → ``(name, value)``, both stripped; the error names ``option``."""
    if "=" not in text:
        raise ParameterError(f"{option} expects name=value, got {text!r}")
    name, value = text.split("=", 1)
    return name.strip(), value.strip()


def assignments(items: list[str] | None, option: str) -> dict[str, str]:
    """Repeated ``option NAME=VALUE`` arguments as a dict (the last one wins)."""
    return dict(assignment(item, option) for item in items or [])
