"""The exceptions of the walkcompass package."""


class InputError(ValueError):
    """Bad input: a file that cannot be read as a recording.

    ``file`` is the file, ``line`` the 1-based line (0 when the problem is the file as a
    whole) and ``message`` what was wrong; ``str(error)`` is "FILE:LINE: MESSAGE".
    """

    def __init__(self, file, line, message):
        self.file = file
        self.line = line
        self.message = message
        super().__init__(f"{file}:{line}: {message}" if line else f"{file}: {message}")

    def __reduce__(self):  # picklable: Dask sends it back from a worker
        return (type(self), (self.file, self.line, self.message))


class SettingError(ValueError):
    """An unknown or out-of-range setting; ``name`` is the setting's name."""

    def __init__(self, name, text):
        self.name = name
        super().__init__(text)

    def __reduce__(self):
        return (type(self), (self.name, str(self)))
