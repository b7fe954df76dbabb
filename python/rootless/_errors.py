"""The exceptions rootless raises."""

from ._ffi import ffi, lib


class RootlessError(Exception):
    """A rootless call failed; ``status`` is the C library's status code
    (rootless/status.h: -1 bad input, -4 integrator, -5 not finite, ...)."""

    def __init__(self, message, status=None):
        super().__init__(message)
        self.status = status


class ProblemError(RootlessError, ValueError):
    """Bad input: a problem file, an override or an argument that is wrong.

    The message is the command-line program's, ``FILE:LINE:COL: key: reason``
    for a problem file (or ``--set KEY=VALUE: key: reason`` for an override);
    ``key``, ``line`` and ``column`` say where (empty and 0 when not known)."""

    def __init__(self, message, status=-1, key="", line=0, column=0):
        super().__init__(message, status)
        self.key = key
        self.line = line
        self.column = column


class SimulationError(RootlessError, RuntimeError):
    """A numerical failure: the integrator stopped, or a value was not finite."""


def status_str(status):
    return ffi.string(lib.rr_status_str(status)).decode()


def raise_for(status, message):
    """Raise the exception for a failed status (never for RR_OK)."""
    message = message or status_str(status)
    if status in (-1, -6):  # RR_ERR_INPUT, RR_ERR_IO: the command line's exit code 2
        raise ProblemError(message, status)
    if status == -8:  # RR_ERR_INTERRUPTED
        raise KeyboardInterrupt(message)
    raise SimulationError(message, status)
