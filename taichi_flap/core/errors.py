"""Exceptions that the command line turns into one-line messages (never a traceback)."""


def _one_line(text, width: int) -> str:
    """text on one line (control characters escaped) in at most ``width`` characters."""
    text = str(text)
    if not text.isprintable():
        text = "".join(c if c.isprintable() else repr(c)[1:-1] for c in text[:width])
    return text if len(text) <= width else text[:width - 3] + "..."


class SceneError(Exception):
    """A scene file that cannot be run: names the file, the key and what was expected. The
    message is always one line of bounded length (the parts are cut and escaped here as a
    last resort; callers keep them short in the first place)."""

    def __init__(self, file: str, key: str, expected: str):
        self.file = _one_line(file, 1000)
        self.key, self.expected = _one_line(key, 200), _one_line(expected, 600)
        key, expected = self.key, self.expected
        where = f"{self.file}: {key}: " if key else f"{self.file}: "
        super().__init__(where + expected)


class NumericalError(Exception):
    """A numerical failure (non-finite value, singular matrix) at a given step."""

    def __init__(self, step: int, t: float, what: str):
        self.step, self.t, self.what = step, t, what
        super().__init__(f"step {step} (t = {t:.6g} s): {what}")
