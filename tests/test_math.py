"""Identities of the shared rotation math, batched, and agreement between representations."""

import numpy as np
import pytest

from sim_core.math import (
    dcm_from_quat,
    euler321_from_quat,
    mrp_from_quat,
    mrp_kinematics,
    mrp_shadow,
    pure,
    quat_angle,
    quat_canonical,
    quat_conjugate,
    quat_error,
    quat_exp,
    quat_from_dcm,
    quat_from_euler321,
    quat_from_mrp,
    quat_from_rotvec,
    quat_kinematics,
    quat_log,
    quat_multiply,
    quat_normalize,
    quat_rotate,
    quat_to_rotvec,
    sat_linear,
    saturate,
    sig,
    skew,
)
from sim_core.math.dual_quaternion import (
    dq_adjoint,
    dq_conjugate,
    dq_from_pose,
    dq_log,
    dq_multiply,
    dq_to_pose,
    dual_cross,
    dual_inertia_apply,
    dual_inertia_solve,
    dual_inner,
    dual_swap,
)

rng = np.random.default_rng(7)
N = 200


def rand_q(n=N):
    return quat_normalize(rng.standard_normal((n, 4)))


def test_product_associative_and_norm_preserving():
    p, q, r = rand_q(), rand_q(), rand_q()
    np.testing.assert_allclose(quat_multiply(quat_multiply(p, q), r), quat_multiply(p, quat_multiply(q, r)), atol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(quat_multiply(p, q), axis=-1), 1.0, atol=1e-14)


def test_hamilton_units():
    i, j, k = np.eye(4)[1], np.eye(4)[2], np.eye(4)[3]
    np.testing.assert_allclose(quat_multiply(i, j), k)
    np.testing.assert_allclose(quat_multiply(j, k), i)
    np.testing.assert_allclose(quat_multiply(i, i), [-1, 0, 0, 0])


def test_conjugate_is_inverse():
    q = rand_q()
    np.testing.assert_allclose(quat_multiply(q, quat_conjugate(q)), np.tile([1, 0, 0, 0], (N, 1)), atol=1e-14)


def test_rotate_matches_sandwich_and_dcm():
    q, v = rand_q(), rng.standard_normal((N, 3))
    sandwich = quat_multiply(quat_multiply(q, pure(v)), quat_conjugate(q))[:, 1:]
    np.testing.assert_allclose(quat_rotate(q, v), sandwich, atol=1e-13)
    np.testing.assert_allclose(np.einsum("bij,bj->bi", dcm_from_quat(q), v), sandwich, atol=1e-13)
    R = dcm_from_quat(q)
    np.testing.assert_allclose(R @ np.swapaxes(R, 1, 2), np.broadcast_to(np.eye(3), R.shape), atol=1e-13)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)


def test_paper_dcm_is_transpose():
    # seed-000 eq. (21): C(q) = (q0² - qvᵀqv) I + 2 qv qvᵀ - 2 q0 S(qv) maps inertial → body
    q = rand_q()
    q0, qv = q[:, 0, None, None], q[:, 1:]
    C = (q0**2 - np.sum(qv**2, -1)[:, None, None]) * np.eye(3) + 2 * qv[:, :, None] * qv[:, None, :] - 2 * q0 * skew(qv)
    np.testing.assert_allclose(C, np.swapaxes(dcm_from_quat(q), 1, 2), atol=1e-13)


def test_dcm_roundtrip():
    q = quat_canonical(rand_q())
    np.testing.assert_allclose(quat_from_dcm(dcm_from_quat(q)), q, atol=1e-12)


def test_exp_log_rotvec():
    phi = rng.uniform(-1, 1, (N, 3)) * 2.5
    q = quat_from_rotvec(phi)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-14)
    np.testing.assert_allclose(quat_exp(quat_log(q)), q, atol=1e-12)
    keep = np.linalg.norm(phi, axis=-1) < np.pi
    np.testing.assert_allclose(quat_to_rotvec(q)[keep], phi[keep], atol=1e-12)
    np.testing.assert_allclose(quat_angle(q)[keep], np.linalg.norm(phi, axis=-1)[keep], atol=1e-12)
    assert np.allclose(quat_log(np.array([1.0, 0, 0, 0])), 0.0)


def test_error_quaternion():
    q, r = rand_q(), rand_q()
    e = quat_error(q, r)
    assert np.all(e[:, 0] >= 0)
    # r ⊗ e reproduces q up to sign
    back = quat_multiply(r, e)
    np.testing.assert_allclose(np.abs(np.sum(back * q, -1)), 1.0, atol=1e-13)
    np.testing.assert_allclose(quat_error(q, q), np.tile([1.0, 0, 0, 0], (N, 1)), atol=1e-14)


def test_kinematics_is_half_E_omega():
    q, w = rand_q(), rng.standard_normal((N, 3))
    q0, qv = q[:, :1], q[:, 1:]
    E_w = np.concatenate([-np.sum(qv * w, -1, keepdims=True), q0 * w + np.cross(qv, w)], -1)
    np.testing.assert_allclose(quat_kinematics(q, w), 0.5 * E_w, atol=1e-14)


def test_mrp_roundtrip_shadow_and_kinematics():
    q = rand_q()
    s = mrp_from_quat(q)
    assert np.all(np.linalg.norm(s, axis=-1) <= 1 + 1e-12)
    np.testing.assert_allclose(quat_canonical(quat_from_mrp(s)), quat_canonical(q), atol=1e-12)
    big = s / np.sum(s * s, -1, keepdims=True) * -1.0  # shadow set of s, |σˢ| >= 1
    np.testing.assert_allclose(mrp_shadow(big), s, atol=1e-12)
    np.testing.assert_allclose(quat_canonical(quat_from_mrp(big)), quat_canonical(q), atol=1e-12)
    # σ̇ from B(σ)ω/4 equals the derivative of σ(q(t)) under q̇ = ½ q ⊗ ω
    w, h = rng.standard_normal((N, 3)), 1e-6
    dq = quat_kinematics(q, w)
    fd = (mrp_from_quat(q + h * dq) - mrp_from_quat(q - h * dq)) / (2 * h)
    np.testing.assert_allclose(mrp_kinematics(s, w), fd, atol=1e-6)


def test_euler321_roundtrip_and_axis_order():
    ang = np.stack([rng.uniform(-3, 3, N), rng.uniform(-1.5, 1.5, N), rng.uniform(-3, 3, N)], -1)
    np.testing.assert_allclose(euler321_from_quat(quat_from_euler321(ang)), ang, atol=1e-10)
    # pure yaw is a rotation about z
    q = quat_from_euler321(np.array([0.3, 0.0, 0.0]))
    np.testing.assert_allclose(q, quat_from_rotvec(np.array([0, 0, 0.3])), atol=1e-15)
    # 3-2-1: q = qz(ψ) ⊗ qy(θ) ⊗ qx(φ)
    a = ang[0]
    comp = quat_multiply(quat_multiply(quat_from_rotvec([0, 0, a[0]]), quat_from_rotvec([0, a[1], 0])),
                         quat_from_rotvec([a[2], 0, 0]))
    np.testing.assert_allclose(quat_from_euler321(a), comp, atol=1e-14)


def test_skew_and_sig_and_saturation():
    a, b = rng.standard_normal((N, 3)), rng.standard_normal((N, 3))
    np.testing.assert_allclose(np.einsum("bij,bj->bi", skew(a), b), np.cross(a, b), atol=1e-14)
    x = np.array([-8.0, -0.25, 0.0, 0.25, 8.0])
    np.testing.assert_allclose(sig(x, 1 / 3), [-2.0, -0.25 ** (1 / 3), 0.0, 0.25 ** (1 / 3), 2.0])
    np.testing.assert_allclose(sig(x, 1.0), x)
    np.testing.assert_allclose(saturate(x, 1.0), [-1, -0.25, 0, 0.25, 1])
    np.testing.assert_allclose(sat_linear(x, 1.0, 2.0), [-1, -0.5, 0, 0.5, 1])


def _assert_cache_sealed():
    """The suite's kernel cache still matches its manifest after kernels were called from
    Python here (:mod:`sim_core.math.compiled`: building blocks compile in memory)."""
    from sim_core import kernel_cache

    assert kernel_cache.problem() is None, kernel_cache.problem()


def test_sig_pair_and_triple_agree_with_sig():
    """One logarithm for two or three exponents gives the powers of sig() to 1e-14 (relative),
    with sign(0) = 0 and nan kept, over errors from 1e-12 to 1e3 of either sign."""
    from sim_core.math import functions

    sig_pair, sig_triple = functions.sig_pair, functions.sig_triple
    rng = np.random.default_rng(3)
    xs = np.concatenate([rng.choice([-1, 1], 200) * 10 ** rng.uniform(-12, 3, 200), [0.0, -0.0]])
    a, b, c = 0.538, 1.4615, 0.7
    for x in xs:
        pair, triple = sig_pair(x, a, b), sig_triple(x, a, b, c)
        for got, p in zip(pair + triple, (a, b, a, b, c)):
            want = float(sig(x, p))
            assert got == pytest.approx(want, rel=1e-14, abs=0.0), (x, p)
            assert np.sign(got) == np.sign(x)
    assert all(np.isnan(v) for v in sig_pair(np.nan, a, b) + sig_triple(np.nan, a, b, c))
    _assert_cache_sealed()


def test_square_root_power_and_mirrored_pair_agree_with_sig():
    """The exponent 1.5 taken as |x| sqrt|x| (abs_pow) and the pair (a, 2 - a) taken with one
    power (sig_mirror) give the powers of sig() to 1e-14 (relative), with sign(0) = 0 and nan
    kept, over errors from 1e-12 to 1e3 of either sign."""
    from sim_core.math import functions

    sig_mirror, sig_pair, sig_triple = functions.sig_mirror, functions.sig_pair, functions.sig_triple
    rng = np.random.default_rng(4)
    xs = np.concatenate([rng.choice([-1, 1], 200) * 10 ** rng.uniform(-12, 3, 200), [0.0, -0.0]])
    a = 0.7 / 1.3  # seed-001's α1 for α = 0.7
    for x in xs:
        got = sig_pair(x, 0.7, 1.5) + sig_triple(x, 1.5, 0.7, 1.5) + sig_mirror(x, a)
        for g, p in zip(got, (0.7, 1.5, 1.5, 0.7, 1.5, a, 2.0 - a)):
            assert g == pytest.approx(float(sig(x, p)), rel=1e-14, abs=0.0), (x, p)
            assert np.sign(g) == np.sign(x)
    assert all(np.isnan(v) for v in sig_pair(np.nan, 0.7, 1.5) + sig_mirror(np.nan, a))
    _assert_cache_sealed()


def _ulps(got, want):
    return np.abs(got - want) / np.spacing(np.abs(want))


def test_lane_exp_and_log_are_within_one_ulp():
    """The branch-free exponential and logarithm that the law's lanes use
    (sim_core/math/lane_elementary.py) against 60-digit decimal arithmetic: within 1 ulp over
    arguments across the whole range (subnormal results and arguments included), and the
    C library's answers at 0, below 0, ±inf, nan and past overflow and underflow."""
    import decimal

    from sim_core.math.lane_elementary import lane_exp, lane_log

    decimal.getcontext().prec = 60
    rng = np.random.default_rng(11)
    xs = np.concatenate([rng.uniform(-708, 709, 2000), rng.uniform(-5, 5, 2000), rng.uniform(-1e-8, 1e-8, 300),
                         rng.uniform(-744, -709, 300)])
    got = np.array([lane_exp(x) for x in xs])
    want = np.array([float(decimal.Decimal(float(x)).exp()) for x in xs])
    normal = want >= 2.2250738585072014e-308
    assert _ulps(got[normal], want[normal]).max() <= 1.0
    assert np.all(np.abs(got[~normal] - want[~normal]) <= 5e-324)  # subnormal: absolute ulp
    ls = np.concatenate([10 ** rng.uniform(-307, 308, 2000), rng.uniform(0.5, 2.0, 2000), 10 ** rng.uniform(-323, -308, 300)])
    got = np.array([lane_log(x) for x in ls])
    want = np.array([float(decimal.Decimal(float(x)).ln()) for x in ls])
    assert _ulps(got, want).max() <= 1.0
    with np.errstate(all="ignore"):
        for x in (0.0, -0.0, -1.0, np.inf, -np.inf, np.nan, 5e-324):
            np.testing.assert_array_equal(lane_log(x), np.log(x), err_msg=str(x))
        for x in (0.0, -1000.0, 1000.0, np.inf, -np.inf, np.nan, 709.78, -745.1, 5e-324):
            np.testing.assert_array_equal(lane_exp(x), np.exp(x), err_msg=str(x))
    _assert_cache_sealed()


def _decimal_half_pi(digits: int) -> "decimal.Decimal":
    """π/2 to ``digits`` digits, by Machin's formula π = 16 atan(1/5) - 4 atan(1/239)."""
    import decimal

    eps = decimal.Decimal(10) ** -(digits + 5)

    def atan_inv(k: int) -> decimal.Decimal:  # atan(1/k) = Σ (-1)^i / ((2i + 1) k^(2i+1))
        total, power, n = decimal.Decimal(0), decimal.Decimal(1) / k, 0
        while power > eps:
            total += (power if n % 2 == 0 else -power) / (2 * n + 1)
            power /= k * k
            n += 1
        return total

    return (16 * atan_inv(5) - 4 * atan_inv(239)) / 2


def _decimal_sin_cos(x: float, half_pi: "decimal.Decimal", digits: int = 70) -> tuple[float, float]:
    """sin x and cos x of a double in decimal arithmetic: x reduced by the nearest multiple of
    π/2, then the Taylor series of the remainder (|r| <= π/4)."""
    import decimal

    with decimal.localcontext() as ctx:
        ctx.prec = digits
        eps = decimal.Decimal(10) ** -(digits + 5)
        X = decimal.Decimal(x)
        n = int((X / half_pi).to_integral_value(decimal.ROUND_HALF_EVEN))
        r = X - n * half_pi
        s, c, term, k = decimal.Decimal(0), decimal.Decimal(0), decimal.Decimal(1), 0
        while k < 2 or abs(term) > eps * (abs(s) + abs(c)):  # term = r^k / k!, until negligible
            s, c = (s, c + term) if k % 4 == 0 else (s + term, c) if k % 4 == 1 else \
                (s, c - term) if k % 4 == 2 else (s - term, c)
            k += 1
            term = term * r / k
        sin, cos = [(s, c), (c, -s), (-s, -c), (-c, s)][n % 4]
        return float(sin), float(cos)


def test_lane_sin_cos_are_within_one_ulp():
    """The branch-free sine and cosine that the quadrotor's Euler kinematics use (every path:
    ``euler_trig_into``, and the compiled loop's vectorised lanes) against 70-digit decimal
    arithmetic: within 1 ulp over small, ordinary, near-multiples-of-π/2 and large arguments
    up to SIN_COS_MAX; past it, and at ±inf and nan, the C library's values; sin(-0) = -0;
    the lanes (sin_cos_lanes) give what one argument at a time does."""
    from sim_core.math.lane_elementary import SIN_COS_MAX, lane_sin_cos, sin_cos, sin_cos_lanes

    rng = np.random.default_rng(17)
    near = np.arange(-40, 41) * (np.pi / 2)
    xs = np.concatenate([rng.uniform(-4, 4, 1500), rng.uniform(-1e-6, 1e-6, 200), rng.uniform(-100, 100, 500),
                         rng.uniform(-SIN_COS_MAX, SIN_COS_MAX, 300), near, np.nextafter(near, np.inf),
                         np.nextafter(near, -np.inf), [0.6283185307179586, 0.7853981633974483, 1e-300, 5e-324]])
    got = np.array([lane_sin_cos(x) for x in xs])
    import decimal

    with decimal.localcontext() as ctx:
        ctx.prec = 80
        half_pi = _decimal_half_pi(80)
    want = np.array([_decimal_sin_cos(float(x), half_pi) for x in xs])
    for i, name in enumerate(("sin", "cos")):
        nonzero = want[:, i] != 0.0
        ulps = _ulps(got[nonzero, i], want[nonzero, i])
        assert ulps.max() <= 1.0, (name, xs[nonzero][ulps.argmax()], ulps.max())
    s, c = lane_sin_cos(-0.0)
    assert s == 0.0 and np.signbit(s) and c == 1.0
    with np.errstate(all="ignore"):
        for x in (SIN_COS_MAX * 1.01, -2e6, 1e300, np.inf, -np.inf, np.nan):
            np.testing.assert_array_equal(sin_cos(x), (np.sin(x), np.cos(x)), err_msg=str(x))
        a = np.concatenate([xs[:40], [1e7, np.nan, -np.inf], xs[40:45]])
        S, C = np.zeros_like(a), np.zeros_like(a)
        sin_cos_lanes(len(a), a, S, C)
        np.testing.assert_array_equal(np.stack([S, C], 1), np.array([sin_cos(x) for x in a]))
    _assert_cache_sealed()


def test_sig_of_log_agrees_with_sig():
    """The branch-free power of the law's lanes gives sig() to 1e-14 (relative), with sign(0)
    = 0 and nan kept, whichever form it is told to take (by the exponential, as |x| sqrt|x|
    for p = 1.5, or either as p says); the forms agree where they overlap."""
    from sim_core.math import functions
    from sim_core.math.lane_elementary import lane_log

    f = functions
    rng = np.random.default_rng(5)
    xs = np.concatenate([rng.choice([-1, 1], 300) * 10 ** rng.uniform(-12, 3, 300), [0.0, -0.0]])
    for x in xs:
        ax = abs(x)
        ln = lane_log(ax)
        for p in (0.7, 1.5, 0.538, 2.0):
            for how in (f.BY_EXP, f.BY_EITHER) + ((f.BY_ROOT,) if p == 1.5 else ()):
                got = f.sig_of_log(x, ax, ln, p, how)
                assert got == pytest.approx(float(sig(x, p)), rel=1e-14, abs=0.0), (x, p, how)
                assert np.sign(got) == np.sign(x)
        assert f.sig_of_log(x, ax, ln, 1.5, f.BY_ROOT) == f.sig_of_log(x, ax, ln, 1.5, f.BY_EITHER)
        assert f.sig_of_log(x, ax, ln, 0.7, f.BY_EXP) == f.sig_of_log(x, ax, ln, 0.7, f.BY_EITHER)
    assert np.isnan(f.sig_of_log(np.nan, np.nan, np.nan, 0.7, f.BY_EITHER))
    _assert_cache_sealed()


def test_dual_quaternion_pose_composition():
    # q̂_ac = q̂_ab ∘ q̂_bc: rotations compose; positions add in the right frames
    q1, q2 = rand_q(), rand_q()
    p1, p2 = rng.standard_normal((N, 3)), rng.standard_normal((N, 3))
    a, b = dq_from_pose(q1, p1), dq_from_pose(q2, p2)
    c = dq_multiply(a, b)
    qc, pc = dq_to_pose(c)
    np.testing.assert_allclose(qc, quat_multiply(q1, q2), atol=1e-13)
    # p expressed in the final body frame: p_c = R(q2)ᵀ p1 + p2
    np.testing.assert_allclose(pc, quat_rotate(quat_conjugate(q2), p1) + p2, atol=1e-12)
    # unit dual quaternion: q̂ ∘ q̂* = 1
    one = dq_multiply(a, dq_conjugate(a))
    np.testing.assert_allclose(one, np.tile([1, 0, 0, 0, 0, 0, 0, 0], (N, 1)), atol=1e-13)


def test_dual_log_is_rotvec_plus_position():
    phi = rng.uniform(-1, 1, (N, 3))
    q, p = quat_from_rotvec(phi), rng.standard_normal((N, 3))
    lg = 2 * dq_log(dq_from_pose(q, p))
    np.testing.assert_allclose(lg[:, :3], phi, atol=1e-12)
    np.testing.assert_allclose(lg[:, 3:], p, atol=1e-12)


def test_dual_adjoint_formula():
    # q̂* ∘ (w + ε u) ∘ q̂ = C w + ε (C u + (C w) × p), C = R(q)ᵀ (seed-002 §2.2)
    q, p = rand_q(), rng.standard_normal((N, 3))
    w, u = rng.standard_normal((N, 3)), rng.standard_normal((N, 3))
    out = dq_adjoint(dq_from_pose(q, p), np.concatenate([w, u], -1))
    Cw, Cu = quat_rotate(quat_conjugate(q), w), quat_rotate(quat_conjugate(q), u)
    np.testing.assert_allclose(out[:, :3], Cw, atol=1e-12)
    np.testing.assert_allclose(out[:, 3:], Cu + np.cross(Cw, p), atol=1e-12)


def test_dual_operators():
    a, b = rng.standard_normal((N, 6)), rng.standard_normal((N, 6))
    cr = dual_cross(a, b)
    np.testing.assert_allclose(cr[:, :3], np.cross(a[:, :3], b[:, :3]))
    np.testing.assert_allclose(cr[:, 3:], np.cross(a[:, :3], b[:, 3:]) + np.cross(a[:, 3:], b[:, :3]))
    np.testing.assert_allclose(dual_swap(dual_swap(a)), a)
    np.testing.assert_allclose(dual_inner(a, b), np.sum(a * b, -1))
    m = rng.uniform(1, 10, N)
    J = np.einsum("bij,bkj->bik", A := rng.standard_normal((N, 3, 3)), A) + np.eye(3)
    mom = dual_inertia_apply(m, J, a)  # m v + ε J ω for a = ω + ε v
    np.testing.assert_allclose(mom[:, :3], m[:, None] * a[:, 3:])
    np.testing.assert_allclose(dual_inertia_solve(m, J, mom), a, atol=1e-10)


@pytest.mark.parametrize("shape", [(4,), (3, 4), (2, 5, 4)])
def test_batched_shapes(shape):
    q = quat_normalize(rng.standard_normal(shape))
    assert quat_multiply(q, q).shape == shape
    assert dcm_from_quat(q).shape == shape[:-1] + (3, 3)
    assert euler321_from_quat(q).shape == shape[:-1] + (3,)


def test_cross_matches_numpy():
    from sim_core.math import cross

    a, b = rng.standard_normal((N, 5, 3)), rng.standard_normal((N, 1, 3))
    np.testing.assert_allclose(cross(a, b), np.cross(a, b), atol=1e-14)
