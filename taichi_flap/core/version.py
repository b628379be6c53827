"""The package's version, the one place it is written (pyproject.toml repeats it for pip)."""
__version__ = "0.1.0"
