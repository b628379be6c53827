"""engine: the unsteady vortex-lattice method on the Python side of the kernels: planforms and
their panel meshes (wing), prescribed rigid motions (kinematics), Fourier trajectories
(trajectory), camber surfaces (camber), the configurations (config), the lattice's state and
its operations (lattice, with evaluation, wake, guard and bindings), and the ``wing`` model's
time loop (simulate).

Imports core, files and the kernels; never the butterfly, the scene loader, pictures or
studies. Everything in the aero frame, SI units.
"""
