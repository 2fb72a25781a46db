"""Exception classes. Every error raised on purpose by ddaframe derives from DdaError."""


def one_line(value) -> str:
    """A message on one line: ``str(value)`` with its whitespace and newlines collapsed (an
    exception of no message: its type's name). For the one-line errors that quote a
    library's message."""
    text = " ".join(str(value).split())
    return text or (type(value).__name__ if isinstance(value, BaseException) else text)


class DdaError(Exception):
    """Base class of all ddaframe errors; ``str(err)`` is a one-line message."""


class SceneError(DdaError, ValueError):
    """Invalid input: a scene (YAML or dict) or an API argument.

    The message names the field (as a path such as ``discs[3].radius``), the value
    and what is allowed. The CLI prints it alone and exits with status 2.
    """


class PluginError(SceneError):
    """A plugin module or entry point could not be loaded or registers a bad term."""


class NumericalError(DdaError, RuntimeError):
    """The computation itself failed (singular system, non-finite solution)."""


class HealthStop(NumericalError):
    """A health monitor crossed its threshold (``scene.health``) and the run stopped.

    The model is left at the last good state (the end of step ``step - 1``). Attributes:
    ``step`` (the failed step), ``check`` (penetration_ratio, energy_growth,
    backward_error, displacement_ratio, iteration_cap, non_finite, solver or step_controller),
    ``value``, ``limit`` and ``discs`` (the disc ids involved).
    """

    def __init__(self, message: str, *, step: int, check: str, value: float = float("nan"),
                 limit: float | None = None, discs=()):
        super().__init__(message)
        self.step = step
        self.check = check
        self.value = value
        self.limit = limit
        self.discs = tuple(int(d) for d in discs)
