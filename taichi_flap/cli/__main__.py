"""``python -m taichi_flap.cli``: the same as ``python -m taichi_flap``."""
import sys

from . import main

if __name__ == "__main__":
    sys.exit(main())
