"""Exception classes. Every error raised on purpose by ddaframe derives from DdaError."""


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
