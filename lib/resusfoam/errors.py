"""Errors shared by the whole package."""
from __future__ import annotations


class InputError(ValueError):
    """Bad user input. ``parameter`` names the offending option/argument (e.g. ``"--radius"`` or ``"radius"``)."""

    def __init__(self, parameter: str, message: str) -> None:
        self.parameter = parameter
        super().__init__(f"{parameter}: {message}")


class RunFailure(RuntimeError):
    """A run failed (a solver step, a study point): exit code 1, one line, no traceback."""


def require_positive(parameter: str, value: float, *, allow_zero: bool = False) -> float:
    """Return ``value`` as float, or raise :class:`InputError` naming ``parameter`` if not > 0 (>= 0 with allow_zero)."""
    v = float(value)
    if not (v >= 0.0 if allow_zero else v > 0.0) or v != v:
        raise InputError(parameter, f"must be {'>= 0' if allow_zero else '> 0'}, got {value!r}")
    return v
