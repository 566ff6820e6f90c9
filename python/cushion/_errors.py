"""The exceptions of the cushion package: the library's typed errors, with
the library's messages (the file, the field and the value they name)."""

from __future__ import annotations

import os
from typing import Optional


class CushionError(Exception):
    """Base class of every error the cushion package raises."""


class InputError(CushionError, ValueError):
    """An input file or argument is unusable: unreadable, not valid TOML or
    CSV, a misspelt or missing field, or a number outside its physical range.

    ``file``, ``field`` and ``value`` are what the message names (None where
    it names none): the file (or the function whose argument it is), the
    field path such as ``layer[2].thickness_mm``, and the offending number.
    """

    def __init__(
        self,
        message: str,
        file: Optional[str] = None,
        field: Optional[str] = None,
        value: Optional[float] = None,
    ) -> None:
        super().__init__(message)
        self.file = file
        self.field = field
        self.value = value


class SolverError(CushionError, RuntimeError):
    """A solve failed: the design does not fit the occupant, the static
    equilibrium or a sweep did not converge (the message names the design)."""


class SearchError(CushionError, RuntimeError):
    """The search was refused or failed (a bad checkpoint, an out folder in
    use, a results folder that could not be written)."""


class ComfortError(CushionError, ValueError):
    """Comfort inputs are unusable: an unknown weighting, a bad sampling
    interval, too few or non-finite samples."""


class SearchInterrupted(KeyboardInterrupt):
    """The search was interrupted (Ctrl-C, or a progress callback that
    raised): its state is checkpointed in ``checkpoint_dir`` (a
    ``pathlib.Path``); ``cushion.resume(checkpoint_dir)`` continues it.
    A ``KeyboardInterrupt``, so that an interrupted script stops as it
    would anywhere else."""

    def __init__(self, message: str, checkpoint_dir: Optional[os.PathLike] = None) -> None:
        super().__init__(message)
        self.checkpoint_dir = checkpoint_dir
