"""butterfly: the paper's butterfly: the preset of Table 1 (preset), the planar multibody
model (multibody), the passive torsion joint (torsion), the time steppers (integrate), the
frozen configuration of a butterfly scene (config), the coupling of the multibody to the
lattice (coupled), the time loop (flight), what a run records (records) and when a free
flight leaves its orbit (departure).

Imports core, files and engine; never the scene loader, pictures or studies.
"""
