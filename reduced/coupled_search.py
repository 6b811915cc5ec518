"""The first detachment of :class:`reduced.CoupledSeta` along load rays: the region's inner loop.

Along a ray ``f = r (cos phi, sin phi)`` the pad lets go where the criterion ``c(r) = r sin phi + 6 lam |m_c|``
(Eq. 2-3) first reaches 1, with ``m_c = r (a . e) + dm`` and ``dm`` the table's interpolant: in ``s = asinh(r /
r_s)`` a cubic on each radial cell of the two tabulated rays either side of ``phi``, weighted by the angular
Hermite basis (:class:`reduced.coupled._Interpolant`). The search has two passes, each a fixed handful of array
operations whatever the number of rays:

1. **scan**: the criterion at :data:`NODES` magnitudes uniform in ``s`` up to the ray's reach; the first node at or
   above 1 brackets the first crossing. The nodes of every ray between the same two tabulated rays coincide (the
   reach is the smaller end of the two), so the radial pieces are evaluated once per pair of tabulated rays and
   each query ray only weighs them (four numbers per node);
2. **Newton in s** on all bracketed rays at once: on each radial cell ``dm`` is a cubic in ``s`` and ``r = r_s
   sinh s``, so the criterion and its slope are closed forms in ``s`` (one gather of the two cells' power-basis
   coefficients and a Horner step per iteration). A ray whose step leaves its bracket (a kink of ``|m_c|``, a
   tangency) or that has not converged after :data:`NEWTON` steps is handed to the safeguarded search (Newton with
   Illinois false position, :func:`safeguarded`) from the same bracket.

Both return a load at or just above the crossing (within ``1e-11`` of it, relative): every stuck load of the ray
lies below it, also to the rounding of another evaluation of the criterion (:data:`ROUNDING`).
"""
from __future__ import annotations

import numpy as np

#: magnitudes per ray at which the criterion is sampled before a crossing is refined
NODES = 20

#: Newton steps of the fast pass (it converges in 3-4 from the false-position start of a scan bracket)
NEWTON = 8

#: most steps of the safeguarded search inside one bracket
SAFEGUARDED = 30

#: relative step (in the load) at which a crossing is converged
RTOL = 1e-11

#: the rounding of an evaluation of the criterion (a value near 1; two evaluations of the same interpolant, in the
#: power basis here and in the Hermite basis of reduced.coupled, differ by up to 4e-15): a returned load lies above
#: its crossing by at least the load this change of the criterion moves
ROUNDING = 1e-14

_FRAC = np.linspace(0.0, 1.0, NODES)


def hermite_weights(t):
    """Cubic Hermite basis values ``(h00, h10, h01, h11)`` at ``t`` in [0, 1]."""
    t2, t3 = t * t, t * t * t
    return 2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + t, -2 * t3 + 3 * t2, t3 - t2


class RaySearch:
    """The detachment search along fixed query rays ``phi`` (n,) of one interpolant (``sp``: a
    :class:`reduced.coupled._Interpolant`), with the model's linear pad-moment gain ``a`` (2,) and aspect ratio
    ``lam``.

    Attributes: ``reach`` (n,) the computed magnitude of each ray and ``first`` (n,) the tabulated ray that sets it
    (as :meth:`reduced.coupled._Interpolant.reach`); ``weights`` (2, 2, 2, n) the angular Hermite weights of ``dm``
    and of ``dm_phi`` (second axis) on the two sides (ray ``j0``, ray ``j1``) for the value (first axis 0) and,
    divided by each side's radial step, for the ``s``-derivative (1); ``inv_h`` (2, n) and ``base`` (2, n) each
    side's inverse radial step and the offset of its pieces in ``sp.dm_pieces``.

    Every pass is a fixed handful of array operations whatever the number of rays (a search of a few rays costs
    about what their count of array operations costs), so the passes keep that count small.
    """

    def __init__(self, sp, gain_ab, lam: float, phi):
        self.phi, self.sp, self.top, self.r_scale = phi, sp, sp.n_r - 1, sp.r_scale
        self.sin = np.sin(phi)
        self.gain = gain_ab[0] * np.cos(phi) + gain_ab[1] * self.sin
        self.six_lam = 6.0 * lam
        j0, j1, t, width = sp.bracket(phi)
        # the reach: the smaller end of the two rays, or the ray's own end on a tabulated ray (_Interpolant.reach)
        first = np.where(sp.r_end[j0] <= sp.r_end[j1], j0, j1)
        self.first = np.where(t <= 1e-12, j0, np.where(t >= 1 - 1e-12, j1, first))
        self.reach = sp.r_end[self.first]
        h00, h10, h01, h11 = hermite_weights(t)
        sides = np.array([j0, j1])
        self.inv_h = 1.0 / sp.h[sides]
        w = np.empty((2, 2, 2, t.size))
        w[0, 0, 0], w[0, 0, 1], w[0, 1, 0], w[0, 1, 1] = h00, h01, h10 * width, h11 * width
        np.multiply(w[0], self.inv_h, out=w[1])
        self.weights = w
        self.j0 = j0
        self.base = sides * self.top

    # --- pass 1: the scan ------------------------------------------------------------------------------
    def scan(self):
        """The criterion less 1 at the nodes of every ray (n, NODES), and the nodes in ``s`` and in ``r`` of the
        groups of rays that share them ((g, NODES) each) with each ray's group (n,)."""
        sp, n_phi, top = self.sp, self.sp.n, self.top
        # the rays between the same two tabulated rays whose reach the same one sets share their nodes: one group each
        key = 2 * self.j0 + (self.first != self.j0)
        mark = np.zeros(2 * n_phi, bool)
        mark[key] = True
        groups = np.flatnonzero(mark)
        inv = (np.cumsum(mark) - 1)[key]
        ja = groups >> 1
        sides = np.array([ja, (ja + 1) % n_phi])  # (2, g)
        s_nodes = sp.s_end[sides[groups & 1, np.arange(groups.size)]][:, None] * _FRAC  # (g, NODES)
        x = np.minimum(s_nodes * (1.0 / sp.h[sides])[:, :, None], top)  # (2, g, NODES)
        i = x.astype(np.intp)
        np.minimum(i, top - 1, out=i)
        u = x - i
        i += sides[:, :, None] * top
        c = np.take(sp.dm_rows, i, axis=1).reshape(2, 4, 2, groups.size, NODES)  # field, power, side
        v = c[:, 3] * u
        v += c[:, 2]
        v *= u
        v += c[:, 1]
        v *= u
        v += c[:, 0]  # (field, side, g, NODES): dm and dm_phi of both sides at the group's nodes
        del c, x, i, u  # (the gathered pieces are the largest arrays of the scan: their memory is reused below)
        # each ray weighs its group's four fields: dm at its nodes, one (n, NODES) array at a time
        v = v.reshape(4, groups.size, NODES)
        w = self.weights[0].reshape(4, -1, 1)
        r_nodes = self.r_scale * np.sinh(s_nodes)
        r = np.take(r_nodes, inv, axis=0)
        crit = r * self.gain[:, None]
        for q in range(4):
            part = np.take(v[q], inv, axis=0)
            part *= w[q]
            crit += part
        np.abs(crit, out=crit)
        crit *= self.six_lam
        r *= self.sin[:, None]
        crit += r
        crit -= 1.0
        return crit, s_nodes, r_nodes, inv

    # --- the criterion at one magnitude per ray ------------------------------------------------------
    def on(self, sel):
        """The per-ray data of the rays ``sel`` for :meth:`criterion` (all rays where ``sel`` is None)."""
        data = (self.inv_h, self.base, self.weights, self.gain, self.sin)
        return data if sel is None else tuple(d[..., sel] for d in data)

    def criterion(self, s, data, deriv: bool = True):
        """At ``s`` (m,) on the rays of ``data`` (:meth:`on`): the criterion less 1, its ``s``-derivative, the
        load ``r`` and ``dr/ds``, and the pad moment; without ``deriv``, the pad moment only.

        On the radial cell ``i`` of each side ``dm = w_m P(u) + w_p Q(u)`` with ``u = s / h - i`` and ``P``, ``Q``
        the cell's cubics of ``dm`` and ``dm_phi``: one gather fetches the cells' coefficients and those of their
        derivatives, weighed once, then one Horner step on both gives the value and the slope. A side can pass its
        ray's end only on a tabulated ray (the reach is the other side's end there): its value is held at the end,
        and its weight there is below 1e-24."""
        inv_h, base, w, gain, sin = data
        x = s * inv_h
        np.minimum(x, self.top, out=x)
        i = x.astype(np.intp)
        np.minimum(i, self.top - 1, out=i)
        u = x - i
        i += base
        g = np.take(self.sp.dm_pieces, i, axis=1).reshape(2, 2, 4, 2, -1)  # kind, field, power, side, ray
        c = g[:, 0] * w[:, 0, None]
        c += g[:, 1] * w[:, 1, None]  # (kind, power, side, ray)
        v = c[:, 3] * u
        v += c[:, 2]
        v *= u
        v += c[:, 1]
        v *= u
        v += c[:, 0]
        d = v[:, 0] + v[:, 1]  # dm and its s-derivative
        rr = np.empty(d.shape)  # r = r_s sinh s and dr/ds
        np.sinh(s, out=rr[0])
        np.cosh(s, out=rr[1])
        rr *= self.r_scale
        mm = rr * gain
        mm += d  # m_c and its s-derivative
        if not deriv:
            return mm[0]
        sg = np.sign(mm[0])
        sg *= self.six_lam
        f = rr * sin
        f += sg * mm
        f[0] -= 1.0
        return f[0], f[1], rr[0], rr[1], mm[0]

    # --- pass 2: Newton ------------------------------------------------------------------------------
    def newton(self, data, s_lo, s_hi, f_lo, f_hi, r_hi):
        """Crossings inside the brackets ``[s_lo, s_hi]`` (criterion less 1: ``f_lo < 0 <= f_hi``; ``r_hi`` the
        load at ``s_hi``) on the rays of ``data``: ``(r, m, ok)``, the load at or just above each crossing, the pad
        moment there and whether Newton converged inside the bracket (where not, ``r`` and ``m`` are meaningless).

        All rays step together until nearly all have converged (a converged ray's further steps stay at its
        crossing), then the few left on their own; a ray is converged where its step is below :data:`RTOL` of the
        load."""
        n = s_lo.size
        out, m_out, ok = np.empty(n), np.empty(n), np.zeros(n, bool)
        with np.errstate(invalid="ignore", divide="ignore"):
            s = s_hi - f_hi * (s_hi - s_lo) / (f_hi - f_lo)  # false position in s
        s = np.where((s > s_lo) & (s < s_hi), s, 0.5 * (s_lo + s_hi))
        idx = None  # all rays
        lo, hi, top = s_lo, s_hi, r_hi
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            for it in range(NEWTON):
                f, df, r, dr, m = self.criterion(s, data)
                step = f / df
                conv = np.abs(step) * dr <= RTOL * r  # (in r: dr/ds times the step in s)
                sn = s - step
                count = np.count_nonzero(conv)
                if count == conv.size or (it == NEWTON - 1) or (count >= 0.75 * conv.size and idx is None):
                    # the point, where it is at or above the crossing; else the Newton point plus its step (the
                    # crossing lies within it at quadratic convergence), never past the bracket: a stuck load lies
                    # below the value returned
                    rn = self.r_scale * np.sinh(sn)
                    # and above it by the load a change of the criterion by its evaluations' rounding moves
                    # (another evaluation of the same interpolant may differ by a few ulp: on a shallow crossing
                    # that is 1e-13 of the load)
                    pad = ROUNDING * dr / np.abs(df)
                    res = np.minimum(top, np.where(f >= 0.0, r, rn + np.abs(rn - r) + 1e-15 * rn) + pad)
                    good = conv & (np.minimum(s, sn) > lo) & (np.maximum(s, sn) < hi)
                    where = slice(None) if idx is None else idx
                    out[where], m_out[where], ok[where] = res, m, good
                    if count == conv.size:
                        break
                    rest = np.flatnonzero(~conv)
                    idx = rest if idx is None else idx[rest]
                    data = tuple(d[..., rest] for d in data)
                    sn, lo, hi, top = sn[rest], lo[rest], hi[rest], top[rest]
                s = sn
        return out, m_out, ok

    def safeguarded(self, data, s_lo, s_hi, f_lo, f_hi):
        """The crossings inside the brackets on the rays of ``data`` by Newton in ``r`` safeguarded by the bracket
        (Illinois false position where a step leaves it; after :data:`SAFEGUARDED` steps the bracket's upper end):
        the load at or just above each crossing."""
        r_s = self.r_scale
        lo, hi = r_s * np.sinh(s_lo), r_s * np.sinh(s_hi)
        out = hi.copy()
        idx = np.arange(s_lo.size)
        with np.errstate(invalid="ignore", divide="ignore"):
            x = hi - f_hi * (hi - lo) / (f_hi - f_lo)
        x = np.where(np.isfinite(x) & (x > lo) & (x < hi), x, 0.5 * (lo + hi))
        side = np.zeros(s_lo.size, int)
        for _ in range(SAFEGUARDED):
            if idx.size == 0:
                break
            f, df_s, _, dr, _ = self.criterion(np.arcsinh(x / r_s), tuple(d[..., idx] for d in data))
            df = df_s / dr
            up = f >= 0.0
            hi, lo = np.where(up, x, hi), np.where(up, lo, x)
            f_hi, f_lo = np.where(up, f, f_hi), np.where(up, f_lo, f)
            # Illinois: an end kept twice in a row counts half (false position then converges superlinearly)
            f_lo = np.where(up & (side == 1), 0.5 * f_lo, f_lo)
            f_hi = np.where(~up & (side == -1), 0.5 * f_hi, f_hi)
            side = np.where(up, 1, -1)
            with np.errstate(invalid="ignore", divide="ignore"):
                xn = x - f / df
                xf = hi - f_hi * (hi - lo) / (f_hi - f_lo)
            xf = np.where(np.isfinite(xf) & (xf > lo) & (xf < hi), xf, 0.5 * (lo + hi))
            xn = np.where(np.isfinite(xn) & (xn > lo) & (xn < hi), xn, xf)
            # (a point at or above the crossing within rounding of it is the crossing: Newton from below lands on it
            # and is refused as leaving the bracket, and false position would only creep up to it)
            done = (np.abs(xn - x) <= RTOL * x) | (hi - lo <= RTOL * hi) | (f == 0.0) | (up & (f <= 1e-14))
            with np.errstate(divide="ignore"):
                pad = ROUNDING / np.abs(df)  # (as in newton)
            out[idx[done]] = np.minimum(hi, np.where(up, x, xn + np.abs(xn - x) + 1e-15 * xn) + pad)[done]
            going = ~done
            idx, lo, hi, x, f_lo, f_hi, side = (v[going] for v in (idx, lo, hi, xn, f_lo, f_hi, side))
        out[idx] = hi  # still going after SAFEGUARDED steps: the bracket's upper end
        return out

    # --- both passes ---------------------------------------------------------------------------------
    def brackets(self) -> "Brackets":
        """Pass 1: the bracket of each ray's first crossing (:class:`Brackets`)."""
        n = self.sin.size
        values, s_nodes, r_nodes, inv = self.scan()
        hit = values >= 0.0
        found = hit.any(axis=1)
        every = bool(found.all())
        sel = None if every else np.flatnonzero(found)
        if not every and sel.size == 0:
            return Brackets(self, found, sel, None, *(np.empty(0),) * 5)
        k = np.argmax(hit if every else hit[sel], axis=1)
        km = k - (k > 0)
        at = np.arange(n) * NODES if every else sel * NODES  # the first node of each ray in the flat values
        grp = (inv if every else inv[sel]) * NODES  # and of its group's nodes
        s_nodes, r_nodes, values = s_nodes.ravel(), r_nodes.ravel(), values.ravel()
        lo, hi = grp + km, grp + k
        return Brackets(self, found, sel, self.on(sel), s_nodes[lo], s_nodes[hi], values[at + km], values[at + k],
                        r_nodes[hi])

    def refine(self, b: "Brackets"):
        """Pass 2 on the bracketed rays of ``b`` (which may hold the rays of several searches of this interpolant,
        :func:`first_detachments`): ``(r, sign)``, the load at or just above each crossing and the sign of the
        pad moment there."""
        data = b.data
        r, m, ok = self.newton(data, b.s_lo, b.s_hi, b.f_lo, b.f_hi, b.r_hi)
        # the sign at the returned load itself where the pad moment is near zero (the tongue's tip) or the fast pass
        # did not converge (those rays: the safeguarded search from the same bracket)
        near = ~ok | (np.abs(m) <= 1e-9 * r * (np.abs(data[3]) + 1.0))
        if near.any():
            j = np.flatnonzero(near)
            sub = tuple(d[..., j] for d in data)
            bad = ~ok[j]
            if bad.any():
                c = j[bad]
                r[c] = self.safeguarded(tuple(d[..., c] for d in data), b.s_lo[c], b.s_hi[c], b.f_lo[c], b.f_hi[c])
            m[j] = self.criterion(np.arcsinh(r[j] / self.r_scale), sub, deriv=False)
        return r, np.sign(m)

    def first_detachment(self):
        """``(r_det, found, sign)`` per ray: the load at or just above the first crossing (``inf`` where the
        criterion stays below 1 up to the reach), whether there is one, and the sign of the pad moment there (0
        where none)."""
        return first_detachments([self.brackets()])[0]


class Brackets:
    """What pass 1 of a :class:`RaySearch` leaves for pass 2: ``found`` (n,) whether the scan brackets a crossing
    on each ray, ``sel`` the bracketed rays (None: all), their criterion data (:meth:`RaySearch.on`), the bracket
    ``[s_lo, s_hi]`` in ``s`` with the criterion less 1 at its ends (``f_lo < 0 <= f_hi``) and the load ``r_hi``
    at its upper end."""

    def __init__(self, search, found, sel, data, s_lo, s_hi, f_lo, f_hi, r_hi):
        self.search, self.found, self.sel, self.data = search, found, sel, data
        self.s_lo, self.s_hi, self.f_lo, self.f_hi, self.r_hi = s_lo, s_hi, f_lo, f_hi, r_hi

    @property
    def size(self) -> int:
        return self.s_lo.size

    def estimate(self):
        """The false-position estimate of each bracketed ray's crossing (n,), ``inf`` where there is none: good to
        about the scan's resolution (where to place further rays, never a result)."""
        n = self.found.size
        out = np.full(n, np.inf)
        if self.size:
            with np.errstate(invalid="ignore", divide="ignore"):
                s = self.s_hi - self.f_hi * (self.s_hi - self.s_lo) / (self.f_hi - self.f_lo)
            s = np.where((s > self.s_lo) & (s < self.s_hi), s, self.s_hi)
            out[slice(None) if self.sel is None else self.sel] = self.search.r_scale * np.sinh(s)
        return out


def first_detachments(brackets):
    """:meth:`RaySearch.first_detachment` of the searches (of one interpolant) whose pass 1 gave ``brackets``,
    with their pass 2 together (one Newton pass costs about its count of array operations, whatever its number of
    rays): ``[(r_det, found, sign), ...]``, one per search."""
    live = [b for b in brackets if b.size]
    r_all = sign_all = np.empty(0)
    if live:
        search = live[0].search
        if len(live) == 1:
            joint = live[0]
        else:
            joint = Brackets(search, None, None,
                             tuple(np.concatenate(d, axis=-1) for d in zip(*(b.data for b in live))),
                             *(np.concatenate([getattr(b, k) for b in live]) for k in ("s_lo", "s_hi", "f_lo", "f_hi", "r_hi")))
        r_all, sign_all = search.refine(joint)
    out, start = [], 0
    for b in brackets:
        n = b.found.size
        r, sign = r_all[start:start + b.size], sign_all[start:start + b.size]
        start += b.size
        if b.sel is None and b.size == n:
            out.append((r, b.found, sign))
            continue
        r_det, sg = np.full(n, np.inf), np.zeros(n)
        if b.size:
            r_det[b.sel], sg[b.sel] = r, sign
        out.append((r_det, b.found, sg))
    return out
