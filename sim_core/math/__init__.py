"""Rotation and nonlinear-function math shared by every component.

Conventions: quaternions are scalar-first Hamilton ``[w, x, y, z]`` mapping body to
inertial (``v_I = q ⊗ v_B ⊗ q*``), arrays are batched over all leading axes, and the last
axis holds the components. There is exactly one implementation of each operation here;
components import it rather than re-deriving it.
"""

from sim_core.math.functions import cross, sig, saturate, sat_linear, sign0  # noqa: F401
from sim_core.math.rotation import skew, dcm_from_quat, quat_from_dcm  # noqa: F401
from sim_core.math.quaternion import (  # noqa: F401
    quat_multiply,
    quat_conjugate,
    quat_normalize,
    quat_rotate,
    quat_error,
    quat_exp,
    quat_log,
    quat_from_rotvec,
    quat_to_rotvec,
    quat_kinematics,
    quat_canonical,
    quat_angle,
    pure,
    quat_from_scalar_last,
    quat_to_scalar_last,
    E_bar_T,
)
from sim_core.math.mrp import mrp_from_quat, quat_from_mrp, mrp_shadow, mrp_kinematics  # noqa: F401
from sim_core.math.euler import euler321_from_quat, quat_from_euler321  # noqa: F401
