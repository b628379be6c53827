import os
import sys

from . import cli, render

if __name__ == "__main__":
    code = cli.main()
    if render.START_FAILED:
        # after a failed Vulkan start Taichi's own teardown at exit may crash (seen once in CI:
        # SIGSEGV after the error line); everything is written by now
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)
