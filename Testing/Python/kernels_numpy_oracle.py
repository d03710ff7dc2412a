"""An independent numpy reference for the Anisotropic Kernels preprocessing.

Written from the equations of thesis 3.4.1-3.4.2 (Yu & Turk's anisotropic
kernels as the thesis adapts them), with dense all-pairs distances: no hash
grid, no neighbour classes, no TBB, nothing shared with
Filters/FluidSurface/Core but the constants and conventions below. It is
meant for small particle sets (a few thousand particles).

Conventions taken from the implementation (not spelled out in the thesis):
- radii are factors of each particle's own h_i; "within r" is |d| <= r for
  the queries (thick boundary, components, neighbour counts) and the weight
  w_ij of eq. 3.5 is non-zero for d < r only;
- the neighbour count of the "fewer than 20 neighbours" rules counts every
  other particle within h_i of x_i (unsmoothed, any component);
- the weighted PCA (eq. 3.6, 3.7) uses the neighbours found within h_i of
  the unsmoothed x_i (the cached neighbourhood the thesis reuses), then
  positions and weights from the smoothed positions, r = h_i, and the
  component rule (inner particles belong to every component);
- rho_i (eq. 3.2) sums the kernels of the thick-boundary particles only
  (inner particles are spheres for the renderer, not kernels);
- k_s(h): inner particles with more than 20 particles within h_i (itself
  included) give k_s = cbrt(1 / det C) of their weighted covariance on
  unsmoothed positions; g = k_s h^2 is averaged in 20 buckets over the h
  range (mean t and mean g per bucket, t = h mapped to [-1, 1]) and fitted
  by a least-squares polynomial of degree <= 4 in t; k_s(h) = g(t(h)) / h^2
  with h clamped to the sampled range. No sample at all: g = 1 / 0.15.
  (Every inner particle is sampled while there are at most 2000.)
- isolated particles (fewer than 20 neighbours, or a covariance without
  extent) without velocity: spheres of radius k_n h_i.
- G = R diag(1 / a) R^T with semi-axes a = h k_s sigma~ (eq. 3.8, 3.9:
  G = R Sigma~^-1 R^T / h with Sigma~^-1 = diag(1 / sigma~) / k_s).
"""
import numpy as np

R_B = 0.8           # thick boundary radius r_b
R_CC = 0.45         # connected component radius r_cc
R_S = 1.25          # smoothing radius r_s = r_b + r_cc
LAMBDA = 0.9
LAMBDA_FEW = 0.1
FEW = 20            # fewer neighbours than this within h: lambda 0.1 / isolated
K_R = 4.0           # anisotropy clamp
K_N = 0.35          # isolated kernel size
BUCKETS = 20
DEGREE = 4
CONTINUUM_G = 1.0 / 0.15
SAMPLE_LIMIT = 2000


def smootherstep_reversed(x):
    """P(x) = 1 - (6x^5 - 15x^4 + 10x^3) on [0, 1], 0 beyond (thesis 3.4.2)."""
    x = np.clip(x, 0.0, None)
    p = 1.0 - (6.0 * x**5 - 15.0 * x**4 + 10.0 * x**3)
    return np.where(x < 1.0, p, 0.0)


def smoothstep_reversed(x):
    """A plausible wrong spline for the negative control: 1 - (3x^2 - 2x^3)."""
    x = np.clip(x, 0.0, None)
    return np.where(x < 1.0, 1.0 - (3.0 * x**2 - 2.0 * x**3), 0.0)


def _components(adjacent):
    """Labels of the connected components of a symmetric boolean matrix (BFS)."""
    n = len(adjacent)
    label = -np.ones(n, dtype=np.int64)
    neighbours = [np.flatnonzero(row) for row in adjacent]
    count = 0
    for start in range(n):
        if label[start] >= 0:
            continue
        label[start] = count
        stack = [start]
        while stack:
            i = stack.pop()
            for j in neighbours[i]:
                if label[j] < 0:
                    label[j] = count
                    stack.append(j)
        count += 1
    return label


def weighted_covariance(y, w):
    """Eq. 3.6 / 3.7 for offsets y (k, 3) with weights w (k)."""
    mean = (w[:, None] * y).sum(axis=0) / w.sum()
    z = y - mean
    return (w[:, None, None] * z[:, :, None] * z[:, None, :]).sum(axis=0) / w.sum()


def scaling_fit(hs, ks):
    """k_s(h) from (h, k_s) samples: bucket means of g = k_s h^2 over t(h), then
    a least-squares polynomial in t. Returns a function of h."""
    g = ks * hs * hs
    ok = np.isfinite(g) & (g > 0) & np.isfinite(hs) & (hs > 0)
    hs, g = hs[ok], g[ok]
    if len(hs) == 0:
        return (lambda h: CONTINUUM_G / (h * h)), True
    lo, hi = hs.min(), hs.max()
    width = hi - lo

    def t_of(h):
        return 2.0 * (np.clip(h, lo, hi) - lo) / width - 1.0 if width > 0 else np.zeros_like(h)

    t = t_of(hs)
    bucket = np.minimum(BUCKETS - 1, ((t + 1.0) * 0.5 * BUCKETS).astype(int))
    tb, gb = [], []
    for b in range(BUCKETS):
        sel = bucket == b
        if sel.any():
            tb.append(t[sel].mean())
            gb.append(g[sel].mean())
    tb, gb = np.array(tb), np.array(gb)
    degree = min(DEGREE, len(tb) - 1)
    vander = np.vander(tb, degree + 1, increasing=True)
    coef = np.linalg.lstsq(vander, gb, rcond=None)[0]

    def ks_of(h):
        h = np.asarray(h, dtype=float)
        return np.polynomial.polynomial.polyval(t_of(h), coef) / (h * h)

    probe = ks_of(np.linspace(lo, hi, 101)) if width > 0 else ks_of(np.array([lo]))
    if not np.all(np.isfinite(probe) & (probe > 0)):
        mean = g.mean()
        return (lambda h: mean / (np.asarray(h, dtype=float) ** 2)), True
    return ks_of, False


def kernels(x, h, kind, weighted=True, clamp=K_R, smoothing=True, components=True,
            spline=smootherstep_reversed, normalisation="detG", density_kernel="own",
            lambda_few=LAMBDA_FEW, smoothing_radius=R_S):
    """The kernel arrays of particles x (n, 3) with smoothing lengths h (n) and
    boundary kinds (n; 0 inner). The keyword arguments switch in the wrong
    variants of the negative controls:
      weighted=False       unweighted covariance (w_ij = 1) in the PCA
      clamp=None           no anisotropy clamp (k_r = infinity)
      smoothing=False      PCA and densities on the unsmoothed positions
      components=False     smoothing and PCA across connected components
      spline=...           another P
      normalisation="h3"   W = P / h_j^3 instead of det(G_j) P
      density_kernel="i"   rho_i = sum_j W(x_i - x_j, G_i) (own G, not G_j)
      lambda_few=0.9       no lambda 0.1 for particles with few neighbours
      smoothing_radius=1   r_s = h instead of r_b + r_cc = 1.25 h
    Returns a dict of numpy arrays in the filter's array names."""
    x = np.asarray(x, dtype=float)
    h = np.asarray(h, dtype=float)
    n = len(x)
    diff = x[None, :, :] - x[:, None, :]              # x_j - x_i at [i, j]
    d = np.sqrt((diff**2).sum(axis=2))
    hi = h[:, None]

    # Thick boundary: within r_b h_i of a boundary particle i.
    boundary = kind != 0
    thick = (boundary[:, None] & (d <= R_B * hi)).any(axis=0)
    tl = np.flatnonzero(thick)

    # Connected components of the thick boundary: |x_i - x_j| <= r_cc h_i.
    near = d <= R_CC * hi
    near = near | near.T
    comp = -np.ones(n, dtype=np.int64)
    comp[tl] = _components(near[np.ix_(tl, tl)])
    if components:
        same = (~thick)[None, :] | (comp[None, :] == comp[:, None])
    else:
        same = np.ones((n, n), dtype=bool)

    # Neighbour counts (others within h_i).
    count = (d <= hi).sum(axis=1) - 1

    # Laplacian smoothing (eq. 3.4, 3.5) of the thick particles.
    rs = smoothing_radius * hi
    w = np.where((d < rs) & same, 1.0 - (d / rs) ** 3, 0.0)
    lam = np.where(count < FEW, lambda_few, LAMBDA)
    xbar = x.copy()
    mean = (w @ x) / w.sum(axis=1)[:, None]
    xbar[tl] = (1.0 - lam[tl, None]) * x[tl] + lam[tl, None] * mean[tl]
    xs = xbar if smoothing else x

    # Kernel scaling k_s(h) from the inner particles.
    inner = np.flatnonzero(~thick)
    if len(inner) > SAMPLE_LIMIT:
        raise ValueError("more inner particles than the filter samples: keep them <= %d" % SAMPLE_LIMIT)
    hs, ks = [], []
    for i in inner:
        nb = np.flatnonzero(d[i] <= h[i])
        if len(nb) <= FEW:
            continue
        q = d[i, nb] / h[i]
        det = np.linalg.det(weighted_covariance(x[nb] - x[i], 1.0 - q**3))
        if det > 0:
            hs.append(h[i])
            ks.append(np.cbrt(1.0 / det))
    ks_of, fallback = scaling_fit(np.array(hs), np.array(ks))

    # Anisotropic kernels: weighted PCA (eq. 3.6-3.9) or isolated spheres.
    G = np.zeros((n, 3, 3))
    axes = np.zeros((n, 3))
    isolated = np.zeros(n, dtype=bool)
    for i in tl:
        a = None
        if count[i] >= FEW:
            nb = np.flatnonzero(d[i] <= h[i])
            y = xs[nb] - xs[i]
            q = np.sqrt((y**2).sum(axis=1)) / h[i]
            use = (q < 1.0) & same[i, nb]
            wi = (1.0 - q[use] ** 3) if weighted else np.ones(use.sum())
            c = weighted_covariance(y[use], wi)
            sigma, r = np.linalg.eigh(c)
            sigma, r = sigma[::-1], r[:, ::-1]
            if sigma[0] > (1e-9 * h[i]) ** 2:
                if clamp is not None:
                    sigma[1:] = np.maximum(sigma[1:], sigma[0] / clamp)
                a = h[i] * ks_of(h[i]) * sigma
                G[i] = r @ np.diag(1.0 / a) @ r.T
        if a is None:
            isolated[i] = True
            a = np.full(3, K_N * h[i])
            G[i] = np.eye(3) / a[0]
        axes[i] = a

    # Densities (eq. 3.2, 3.3) over the thick-boundary kernels.
    det_g = 1.0 / axes[tl].prod(axis=1)
    norm = det_g if normalisation == "detG" else 1.0 / h[tl] ** 3
    rho = np.zeros(n)
    centres = xs[tl]
    for k, i in enumerate(tl):
        r = xs[i] - centres                                    # x_i - x_j over the kernels j
        if density_kernel == "own":
            u = np.einsum("jab,jb->ja", G[tl], r)              # G_j (x_i - x_j)
        else:
            u = r @ G[i].T                                     # G_i (x_i - x_j)
        rho[i] = (norm * spline(np.sqrt((u**2).sum(axis=1)))).sum()
    coefficient = np.zeros(n)
    coefficient[tl] = det_g / rho[tl]

    return {
        "thick": thick, "ComponentId": comp, "isolated": isolated, "fallback": fallback,
        "SmoothedPosition": xbar, "KernelMatrix": G.reshape(n, 9), "PrincipalStretch": axes,
        "Density": rho, "KernelCoefficient": coefficient, "count": count,
    }
