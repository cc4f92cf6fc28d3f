"""Uniform pressure on shell elements (LS-DYNA *LOAD_SHELL_SET / *LOAD_SEGMENT): the force
-p(t) A n on each loaded shell (A n = (x3 - x1) x (x4 - x2) / 2 at x^n, n by the right-hand rule
of n1..n4: a positive pressure pushes against the normal, as LS-DYNA's), a quarter to each node
(a third for triangles, n3 = n4). The forces go into their own nodal array, which the node
update adds to the external loads, so their work is external work (tyre inflation)."""
import warp as wp

from .common import CurveTable, curve_value

wp.set_module_options({"enable_backward": False})


@wp.kernel
def shell_pressure_forces(sh_nodes: wp.array2d(dtype=int), sh_failed: wp.array(dtype=int), shells: wp.array(dtype=int),
                          curve: wp.array(dtype=int), scale: wp.array(dtype=float), curves: CurveTable,
                          x: wp.array(dtype=wp.vec3d), time: wp.array(dtype=wp.float64), f_load: wp.array(dtype=wp.vec3)):
    """F = -p(t^n) A n shared by the loaded shell's nodes."""
    k = wp.tid()
    e = shells[k]
    if sh_failed[e] != 0:
        return
    p = scale[k]
    if curve[k] >= 0:
        p = p * curve_value(curves, curve[k], float(time[0]))
    n1 = sh_nodes[e, 0]
    n2 = sh_nodes[e, 1]
    n3 = sh_nodes[e, 2]
    n4 = sh_nodes[e, 3]
    an = 0.5 * wp.cross(wp.vec3(x[n3] - x[n1]), wp.vec3(x[n4] - x[n2]))
    F = -p * an
    if n3 == n4:
        F = F / 3.0
        wp.atomic_add(f_load, n1, F)
        wp.atomic_add(f_load, n2, F)
        wp.atomic_add(f_load, n3, F)
    else:
        F = 0.25 * F
        wp.atomic_add(f_load, n1, F)
        wp.atomic_add(f_load, n2, F)
        wp.atomic_add(f_load, n3, F)
        wp.atomic_add(f_load, n4, F)
