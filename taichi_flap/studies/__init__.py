"""studies: what is learned from many runs of a scene: convergence studies (study, with the
numbers of converge and the figures of plots), the periodic-orbit search of section 3.1 and
its Floquet multipliers (periodic, trim, floquet), thin-airfoil checks (thin_airfoil), and the
process pool or Dask cluster that runs the levels (runner).

Above the api: a study runs scenes through ``api.run``. Imports everything below; only the
command line imports it.
"""
