"""Exceptions that the command line turns into one-line messages (never a traceback)."""


class SceneError(Exception):
    """A scene file that cannot be run: names the file, the key and what was expected."""

    def __init__(self, file: str, key: str, expected: str):
        self.file, self.key, self.expected = str(file), key, expected
        where = f"{self.file}: {key}: " if key else f"{self.file}: "
        super().__init__(where + expected)


class NumericalError(Exception):
    """A numerical failure (non-finite value, singular matrix) at a given step."""

    def __init__(self, step: int, t: float, what: str):
        self.step, self.t, self.what = step, t, what
        super().__init__(f"step {step} (t = {t:.6g} s): {what}")
