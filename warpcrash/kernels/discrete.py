"""Discrete elements between two nodes: springs (linear, nonlinear curve) and viscous dampers.

LS-DYNA *ELEMENT_DISCRETE with *MAT_SPRING_ELASTIC (F = K dL), *MAT_SPRING_NONLINEAR_ELASTIC
(F = curve(dL)) and *MAT_DAMPER_VISCOUS (F = C dL/dt). Force positive in tension.
"""
import warp as wp

from .common import BIG_DT, CurveTable, curve_gradient, curve_value

wp.set_module_options({"enable_backward": False})

DISCRETE_SPRING_LINEAR = wp.constant(0)
DISCRETE_SPRING_CURVE = wp.constant(1)
DISCRETE_DAMPER = wp.constant(2)


@wp.func
def effective_mass(m1: float, m2: float):
    # m1 m2 / (m1 + m2); a massless (fixed) end counts as infinitely heavy
    if m1 <= 0.0:
        return m2
    if m2 <= 0.0:
        return m1
    return m1 * m2 / (m1 + m2)


@wp.kernel
def discrete_forces(
    d_nodes: wp.array2d(dtype=int),
    d_kind: wp.array(dtype=int),
    d_coef: wp.array(dtype=float),
    d_curve: wp.array(dtype=int),
    d_len0: wp.array(dtype=float),
    d_scale: wp.array(dtype=float),
    curves: CurveTable,
    mass: wp.array(dtype=float),
    x: wp.array(dtype=wp.vec3d),
    v: wp.array(dtype=wp.vec3d),
    dt: wp.array(dtype=float),
    dt_offset: int,
    d_force: wp.array(dtype=float),
    d_ie: wp.array(dtype=wp.float64),
    f: wp.array(dtype=wp.vec3),
    elem_dt: wp.array(dtype=float),
):
    """Axial force of each discrete element at x^n; energy F dL; stable dt 2 sqrt(m_eff / k)."""
    e = wp.tid()
    n1 = d_nodes[e, 0]
    n2 = d_nodes[e, 1]
    h = dt[1]
    dx = wp.vec3(x[n2] - x[n1])
    l = wp.length(dx)
    nrm = wp.vec3(1.0, 0.0, 0.0)
    if l > 1.0e-12:
        nrm = dx / l
    ldot = wp.dot(wp.vec3(v[n2] - v[n1]), nrm)
    kind = d_kind[e]
    sc = d_scale[e]
    coef = d_coef[e] * sc
    meff = effective_mass(mass[n1], mass[n2])
    F = float(0.0)
    dte = float(BIG_DT)
    if kind == DISCRETE_DAMPER:
        F = coef * ldot
        d_ie[e] = d_ie[e] + wp.float64(F * ldot * h)
        if coef > 0.0 and meff > 0.0:
            dte = 2.0 * meff / coef
    else:
        defl = l - d_len0[e]
        k = coef
        if kind == DISCRETE_SPRING_CURVE:
            cv = d_curve[e]
            F = sc * curve_value(curves, cv, defl)
            k = wp.abs(sc * curve_gradient(curves, cv, defl))
        else:
            F = coef * defl
        d_ie[e] = d_ie[e] + wp.float64(0.5 * (F + d_force[e]) * ldot * h)
        if k > 0.0 and meff > 0.0:
            dte = 2.0 * wp.sqrt(meff / k)
    d_force[e] = F
    wp.atomic_add(f, n1, F * nrm)
    wp.atomic_sub(f, n2, F * nrm)
    elem_dt[dt_offset + e] = dte
