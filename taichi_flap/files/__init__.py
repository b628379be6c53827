"""files: what a run writes and how: the output folder and its ownership, manifest, streams
and checkpoints (run_folder), the snapshots of the vortex system (snapshots) and their
ParaView files (vtk_files), and the frozen options of a scene's ``output:`` block
(output_options).

Below the solvers: their loops hand a recorder the state to write, and the configurations
carry the output options. Imports only core; never a solver, the scene loader or a picture.
"""
