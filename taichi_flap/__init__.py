"""taichi_flap: flapping flight by an unsteady vortex-ring panel method with a free wake."""
__version__ = "0.1.0"
