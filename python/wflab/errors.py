"""wflab's exceptions, raised by the compiled core and by the pure-Python parts alike."""


class ConfigError(ValueError):
    """Bad input: a case or controller key, a value out of range, a file that does not parse.

    ``issues`` lists every problem found, each a dict with ``key`` (the key path, e.g.
    ``"farm.turbines[4].x_m"``), ``value`` (as given) and ``allowed`` (what would be accepted).
    ``key``, ``value`` and ``allowed`` are those of the first issue. The CLI exits with 2 on it.
    """

    def __init__(self, message, issues=()):
        super().__init__(message)
        self.issues = [dict(i) for i in issues]
        first = self.issues[0] if self.issues else {"key": "", "value": "", "allowed": ""}
        self.key = first["key"]
        self.value = first["value"]
        self.allowed = first["allowed"]


class NumericalError(RuntimeError):
    """A numerical failure (divergence, NaN, singular matrix) at ``step`` (1-based), simulated
    time ``time_s``, in ``where`` (the component and cell, e.g. ``"linear solve: u[33][6]"``),
    with ``detail``. The CLI exits with 3 on it. No results are returned or written."""

    def __init__(self, message, step=0, time_s=0.0, where="", detail=""):
        super().__init__(message)
        self.step = step
        self.time_s = time_s
        self.where = where
        self.detail = detail


class IoError(OSError):
    """An output that cannot be written (a folder that cannot be created, a full disk, no
    permission): ``path`` and ``reason``. The CLI exits with 4 on it."""

    def __init__(self, message, path="", reason=""):
        super().__init__(message)
        self.path = path
        self.reason = reason
