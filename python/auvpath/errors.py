"""Exception hierarchy of auvpath.

Every error raised by the library derives from :class:`AuvPathError`.
Configuration errors are also :class:`ValueError`, so code that already
catches ``ValueError`` keeps working.
"""

from __future__ import annotations

__all__ = ["AuvPathError", "AuvPathWarning", "ConfigError", "SimulationError"]


class AuvPathError(Exception):
    """Base class of every auvpath error."""


class ConfigError(AuvPathError, ValueError):
    """A scenario, parameter or constructor argument was rejected.

    Parameters
    ----------
    message:
        Human-readable explanation naming the key and the allowed range.
    key:
        The offending key, section-qualified where known (``"controller.k1"``),
        or ``None``; for a scenario with several problems, the first one's.
    errors:
        Every problem of a scenario, each a ``ConfigError`` with its own
        ``key`` and ``message`` (``[self]`` when there is one).
    """

    def __init__(self, message: str, key: str | None = None, errors: list[ConfigError] | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.key = key
        self.errors: list[ConfigError] = list(errors) if errors else [self]

    def __str__(self) -> str:
        return self.message


class SimulationError(AuvPathError):
    """A step-level call met a state it cannot handle (non-finite input,
    vanishing speed or denominator, irregular path).

    ``simulate()`` never raises this: it returns the partial result with a
    failure ``status`` instead.
    """

    def __init__(self, message: str, cause: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.cause = cause

    def __str__(self) -> str:
        return self.message


class AuvPathWarning(UserWarning):
    """A scenario that is valid but probably not what was meant.

    For example switching bounds of the robust controller that do not contain
    the controller model's own value (``controller.q1`` not bracketing
    ``Y_v/m_v`` of ``[controller.model]``): allowed, because the user may know
    better, but usually a typo. Silence it with :mod:`warnings` filters.
    """
