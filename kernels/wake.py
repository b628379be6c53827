"""Wake vertex motion: convection by the freestream and free-wake roll-up."""
import taichi as ti


@ti.kernel
def displace(
    pts: ti.types.ndarray(dtype=ti.f64, ndim=2),
    n_pts: ti.i32,
    u: ti.types.ndarray(dtype=ti.f64, ndim=2),
    scale: ti.f64,
    shift: ti.types.ndarray(dtype=ti.f64, ndim=1),
):
    """pts[:, i] += scale * u[:, i] + shift for i < n_pts (forward-Euler step of material
    points: u an induced velocity in m/s, scale a time in s, shift a displacement in m)."""
    ti.loop_config(serialize=True)  # light: a parallel dispatch costs more
    for i in range(n_pts):
        for k in ti.static(range(3)):
            pts[k, i] += scale * u[k, i] + shift[k]
