"""The exceptions quadsim raises."""

from __future__ import annotations

from typing import Optional


class QuadsimError(RuntimeError):
    """A failure of quadsim that is not a world file's fault (a log that cannot be written, an
    environment used out of order, ...)."""


class WorldError(ValueError):
    """A world file (or the vehicle it names) that quadsim refuses.

    Attributes: ``file`` (the world file), ``line`` (1-based, when known), ``key`` (the field,
    e.g. ``controller.k1``, when known), ``value`` (as written) and ``reason`` (what is allowed).
    ``str(error)`` is the command-line tool's message: ``file:line: key = value: reason``.
    """

    def __init__(
        self,
        message: str,
        file: str,
        line: Optional[int] = None,
        key: Optional[str] = None,
        value: Optional[str] = None,
        reason: str = "",
    ) -> None:
        super().__init__(message)
        self.file = file
        self.line = line
        self.key = key
        self.value = value
        self.reason = reason
