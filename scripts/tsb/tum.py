"""TUM trajectories and APE exactly as evo computes it (evo.core.sync, evo.core.geometry, evo_ape).

Association (evo sync.matching_time_indices): for every stamp of the shorter trajectory, the
nearest stamp of the longer one, kept if |dt| <= t_max_diff (default 0.01 s); no interpolation.
Alignment (evo geometry.umeyama_alignment, Umeyama 1991): R, t (and s for Sim(3)) minimising
sum ||y_i - (s R x_i + t)||^2 with x the estimate and y the reference positions.
APE (translation part): e_i = ||y_i - (R x_i + t)||; rmse = sqrt(mean e^2), std = population std.
"""

import numpy as np


def read_tum(path):
    """(stamps [s] float64 (n,), positions (n,3), quaternions xyzw (n,4)). Comments '#' skipped."""
    rows = []
    with open(path) as fh:
        for ln, line in enumerate(fh, 1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            f = s.replace(",", " ").split()
            if len(f) != 8:
                raise ValueError("%s:%d: expected 8 fields (t tx ty tz qx qy qz qw), got %d" % (path, ln, len(f)))
            rows.append([float(x) for x in f])
    if not rows:
        raise ValueError("%s: no poses" % path)
    a = np.asarray(rows, dtype=np.float64)
    return a[:, 0], a[:, 1:4], a[:, 4:8]


def matching_time_indices(stamps_1, stamps_2, max_diff=0.01):
    """evo's matching: for each stamp of stamps_1 the nearest of stamps_2 within max_diff."""
    s2 = np.asarray(stamps_2)
    order = np.argsort(s2, kind="stable")
    s2s = s2[order]
    i1, i2 = [], []
    for k, t in enumerate(stamps_1):
        j = int(np.searchsorted(s2s, t))
        best = None
        for c in (j - 1, j):
            if 0 <= c < len(s2s):
                d = abs(s2s[c] - t)
                # np.argmin returns the first minimum in original order; ties are measure-zero here.
                if best is None or d < best[0]:
                    best = (d, c)
        if best is not None and best[0] <= max_diff:
            i1.append(k)
            i2.append(int(order[best[1]]))
    return np.asarray(i1, dtype=int), np.asarray(i2, dtype=int)


def associate(ref_t, est_t, max_diff=0.01):
    """Index arrays (i_ref, i_est) of the associated pairs, iterating over the shorter trajectory."""
    if len(est_t) > len(ref_t):
        i_ref, i_est = matching_time_indices(ref_t, est_t, max_diff)
    else:
        i_est, i_ref = matching_time_indices(est_t, ref_t, max_diff)
    return i_ref, i_est


def umeyama(x, y, with_scale=False):
    """R (3,3), t (3,), c such that y ~ c R x + t; x, y of shape (n,3) (evo's umeyama_alignment)."""
    x = np.asarray(x, dtype=np.float64).T
    y = np.asarray(y, dtype=np.float64).T
    m, n = x.shape
    if n < 3:
        raise ValueError("Umeyama alignment needs at least 3 associated poses, got %d" % n)
    mean_x = x.mean(axis=1)
    mean_y = y.mean(axis=1)
    sigma_x = 1.0 / n * (np.linalg.norm(x - mean_x[:, None]) ** 2)
    cov_xy = (y - mean_y[:, None]) @ (x - mean_x[:, None]).T / n
    u, d, v = np.linalg.svd(cov_xy)
    if np.count_nonzero(d > np.finfo(d.dtype).eps) < m - 1:
        raise ValueError("degenerate covariance rank, Umeyama alignment is not possible")
    s = np.eye(m)
    if np.linalg.det(u) * np.linalg.det(v) < 0.0:
        s[m - 1, m - 1] = -1
    r = u @ s @ v
    c = 1.0 / sigma_x * np.trace(np.diag(d) @ s) if with_scale else 1.0
    t = mean_y - c * (r @ mean_x)
    return r, t, c


def quat_to_rot(q):
    """Rotation matrices (n,3,3) of unit quaternions xyzw (n,4)."""
    q = np.asarray(q, dtype=np.float64)
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], axis=-1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], axis=-1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], axis=-1),
    ], axis=1)


class Ape:
    """Result of ape(): aligned estimate positions, per-pair errors [m] and their statistics."""

    def __init__(self, t, errors, est_aligned, ref, r, trans, scale):
        self.t = t                      # stamps of the pairs (reference clock) [s]
        self.errors = errors            # translation errors [m]
        self.est_aligned = est_aligned  # (n,3) aligned estimate positions
        self.ref = ref                  # (n,3) reference positions
        self.r, self.trans, self.scale = r, trans, scale
        self.pairs = len(errors)
        self.rmse = float(np.sqrt(np.mean(errors ** 2)))
        self.mean = float(np.mean(errors))
        self.median = float(np.median(errors))
        self.std = float(np.std(errors))
        self.min = float(np.min(errors))
        self.max = float(np.max(errors))
        self.sse = float(np.sum(errors ** 2))


def ape(ref, est, align="se3", max_diff=0.01):
    """APE of est against ref, each (stamps, positions, quats) as read_tum returns."""
    ref_t, ref_p, ref_q = ref
    est_t, est_p, est_q = est
    i_ref, i_est = associate(ref_t, est_t, max_diff)
    if len(i_ref) == 0:
        raise ValueError("no pose pairs associate within %.3f s" % max_diff)
    y = ref_p[i_ref]
    x = est_p[i_est]
    if align in ("se3", "sim3"):
        r, trans, c = umeyama(x, y, with_scale=(align == "sim3"))
    elif align == "none":
        r, trans, c = np.eye(3), np.zeros(3), 1.0
    elif align == "origin":
        # evo align_origin: T_ref0 * T_est0^-1 applied to the estimate.
        r_ref0 = quat_to_rot(ref_q[i_ref[:1]])[0]
        r_est0 = quat_to_rot(est_q[i_est[:1]])[0]
        r = r_ref0 @ r_est0.T
        trans = y[0] - r @ x[0]
        c = 1.0
    else:
        raise ValueError("align must be none|se3|sim3|origin, got '%s'" % align)
    xa = c * (x @ r.T) + trans
    e = np.linalg.norm(y - xa, axis=1)
    return Ape(ref_t[i_ref], e, xa, y, r, trans, c)


def apply_alignment(positions, a):
    """Positions (n,3) of a whole estimate under the alignment of an Ape result."""
    return a.scale * (np.asarray(positions) @ a.r.T) + a.trans


def _central_window(t, window_s):
    """Per stamp, the first and last stamp within +-window_s/2 and their time difference."""
    lo = np.searchsorted(t, t - window_s / 2.0, side="left")
    hi = np.clip(np.searchsorted(t, t + window_s / 2.0, side="right") - 1, 0, len(t) - 1)
    return lo, hi, t[hi] - t[lo]


def speed(stamps, positions, window_s=0.2):
    """Linear speed [m/s] at each stamp: central difference over about +-window_s/2."""
    t = np.asarray(stamps)
    p = np.asarray(positions)
    lo, hi, dt = _central_window(t, window_s)
    v = np.zeros(len(t))
    ok = dt > 0
    v[ok] = np.linalg.norm(p[hi[ok]] - p[lo[ok]], axis=1) / dt[ok]
    return v


def angular_speed(stamps, quats, window_s=0.2):
    """Angular speed [rad/s] at each stamp: the angle of R(t-)^T R(t+) over the same central
    window as speed()."""
    t = np.asarray(stamps)
    r = quat_to_rot(quats)
    lo, hi, dt = _central_window(t, window_s)
    d = np.einsum("nji,njk->nik", r[lo], r[hi])  # R_lo^T R_hi
    ang = np.arccos(np.clip((np.trace(d, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0))
    w = np.zeros(len(t))
    ok = dt > 0
    w[ok] = ang[ok] / dt[ok]
    return w
