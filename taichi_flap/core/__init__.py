"""core: what every other package stands on, and no physics: the exceptions the command line
turns into one-line messages (errors), the one call of ``ti.init`` and the thread settings
(runtime), atomic file writes (output), the run's health and its limits (health), the
monitor asked between two steps (monitor) and the version.

Imports nothing of taichi_flap but the kernels' compile-time settings (runtime sets them
before the first launch).
"""
