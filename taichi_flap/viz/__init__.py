"""viz: pictures of a run: the figures of its time series (plots), the Fig. 6 flow field
(field computes it from a snapshot with the kernels' Biot-Savart sum, field_figure draws it),
the 3D view and video (view, render with Taichi GGUI, render_mpl with Matplotlib) and the glue
that makes what a scene asks for (pictures).

Reads runs and snapshots; imports core, files, engine and butterfly (for their frames and
bodies) and the kernels; never the scene loader's internals, the api or the studies.
"""
