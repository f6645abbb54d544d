"""MIMIC reference: values of one action (spec 6), blending (spec 7),
sampling and thinning (spec 8).

Deliberately naive: at every sample instant every action of the parameter is
looked at.  Instants are integer nanoseconds; oscillation phases are exact
Fractions; values are binary floats.
"""
import math
from fractions import Fraction

from mimic_model import NS, preorder, round_half_away

REST = 0.0          # no profile: every parameter rests at 0
JUMP_EPS = 1e-12    # |left limit - value| above this is written as a jump


# ----------------------------------------------------------------- shapes ---

def shape_fn(name):
    if name == 'linear':
        return lambda u: u
    if name == 'sin':
        return lambda u: (1 - math.cos(math.pi * u)) / 2
    if name == 'log':
        return lambda u: math.log10(1 + 9 * u)
    if name == 'exp':
        return lambda u: (10 ** u - 1) / 9
    raise ValueError(name)


def move(x, y, f, u):
    """From level x to level y, at fraction u of the way, with shape f."""
    if u >= 1:
        return y
    return x + (y - x) * f(u)


# ---------------------------------------------------------------- actions ---

class Atom:
    """One atomic action with its resolved activation interval [act, b)."""

    def __init__(self, node, order):
        self.node, self.order = node, order
        self.kind, self.param = node.kind, node.param
        self.blend = node.blend
        self.f = shape_fn(node.shape)
        self.a = node.start
        if self.kind == 'fade':
            self.D = node.I + node.H + node.O
            self.act = self.a
        elif self.kind == 'oscillation':
            self.D = node.D
            self.act = self.a
        else:
            self.D = node.times[-1]
            self.act = self.a + node.times[0]
        self.end = self.a + self.D              # the timeline end
        self.b = self.end if self.D > 0 else self.act   # zero duration: never active
        self.target = False     # connect target (fade-in flat at v)
        self.next = None        # for connect fades: the next action
        self.e = REST           # fade-out level

    def start_level(self):
        """The level this action starts at, as seen by a connecting predecessor."""
        if self.kind == 'fade':
            return self.node.v
        if self.kind == 'oscillation':
            return self.node.lo
        return self.node.values[0]

    # value at t (act <= t < b) or left limit at t (act < t <= b)
    def curve(self, t, left):
        n, tau = self.node, t - self.a
        if self.kind == 'fade':
            return self.fade_curve(n, tau, left)
        if self.kind == 'oscillation':
            p = n.phi * Fraction(tau, NS)
            p -= p.__floor__()                      # frac(phi * tau), exact
            w = self.f(float(2 * p)) if p <= Fraction(1, 2) else self.f(float(2 - 2 * p))
            return n.lo + (n.hi - n.lo) * w
        ts, vs = n.times, n.values
        if left:    # smallest k with t_{k+1} >= tau; then t_k < tau
            k = next(k for k in range(len(ts) - 1) if ts[k + 1] >= tau)
        else:       # largest k with t_k <= tau; then t_{k+1} > tau
            k = max(k for k in range(len(ts) - 1) if ts[k] <= tau)
        return move(vs[k], vs[k + 1], self.f, (tau - ts[k]) / (ts[k + 1] - ts[k]))

    def fade_curve(self, n, tau, left):
        I, H, O = n.I, n.H, n.O
        s0 = n.v if self.target else REST

        def before(x):      # tau in the piece that ends at x
            return tau <= x if left else tau < x
        if before(I):
            return move(s0, n.v, self.f, tau / I)
        if before(I + H):
            return n.v
        if before(I + H + O):
            return move(n.v, self.e, self.f, (tau - I - H) / O)
        return self.e       # connect hold


def collect_atoms(root):
    atoms = [Atom(n, i) for i, n in enumerate(
        x for x in preorder(root) if x.kind in ('fade', 'oscillation', 'keyframes'))]
    resolve_connect(atoms)
    return atoms


def resolve_connect(atoms):
    """Spec 6.2: the next action of a connect fade is the other action on the
    same parameter, of non-zero D, with the earliest activation at or after
    a+I+H; ties go to the first in the expanded program."""
    for x in atoms:
        if x.kind != 'fade' or not x.node.connect:
            continue
        edge = x.a + x.node.I + x.node.H
        cands = [y for y in atoms if y is not x and y.param == x.param
                 and y.D > 0 and y.act >= edge]
        if not cands:
            continue                        # warning; e stays at rest
        nxt = min(cands, key=lambda y: (y.act, y.order))
        x.next, x.e = nxt, nxt.start_level()
        if nxt.kind == 'fade':
            nxt.target = True
        if x.D > 0 and nxt.act > x.b:
            x.b = nxt.act                   # hold e until the next one starts


# --------------------------------------------------------------- blending ---

def blend(items):
    """items: list of (atom, c).  Spec 7 (no clamping without a profile)."""
    if not items:
        return REST
    over = [it for it in items if it[0].blend == 'overwrite']
    if over:
        return max(over, key=lambda it: (it[0].act, it[0].order))[1]
    if any(it[0].blend == 'average' for it in items):
        return sum(c for _, c in items) / len(items)
    return REST + sum(c - REST for _, c in items)


def value_at(atoms, t):
    return blend([(x, x.curve(t, False)) for x in atoms if x.act <= t < x.b])


def left_limit_at(atoms, t):
    return blend([(x, x.curve(t, True)) for x in atoms if x.act < t <= x.b])


# --------------------------------------------------------------- sampling ---

def frames(T, rate):
    """Frame k at round(k*1e9/R) ns, for 0 <= t <= T."""
    out, k = [], 0
    while True:
        t = round_half_away(Fraction(k * NS) / rate)
        if t > T:
            return out
        out.append(t)
        k += 1


def breakpoints(x):
    n = x.node
    pts = {x.a, x.act, x.end, x.b}
    if x.kind == 'fade':
        pts |= {x.a + n.I, x.a + n.I + n.H}
    elif x.kind == 'keyframes':
        pts |= {x.a + tk for tk in n.times}
    else:   # half periods: p = 0 or 1/2
        m = 0
        while True:
            t = x.a + round_half_away(Fraction(m * NS) / (2 * n.phi))
            if t > x.end:
                break
            pts.add(t)
            m += 1
    return pts


def sample_track(atoms, T, frame_list):
    instants = set(frame_list) | {0, T}
    for x in atoms:
        instants |= breakpoints(x)
    pairs = []
    for t in sorted(i for i in instants if 0 <= i <= T):
        if t == 0:
            pairs.append((t, value_at(atoms, t)))
        elif t == T:
            pairs.append((t, left_limit_at(atoms, t)))
        else:
            ll, v = left_limit_at(atoms, t), value_at(atoms, t)
            if abs(ll - v) > JUMP_EPS:
                pairs.append((t, ll))
            pairs.append((t, v))
    return pairs


# --------------------------------------------------------------- thinning ---

def thin(pairs, eps):
    """Remove every sample that the linear interpolation of the remaining
    output reproduces within eps.  The two pairs of a jump stay; between
    jumps a greedy 'sleeve' keeps the farthest endpoint such that every
    removed sample in between is within eps of the kept chord."""
    runs, cur = [], [pairs[0]]
    for p in pairs[1:]:
        if p[0] == cur[-1][0]:          # a jump: close the run at the left limit
            runs.append(cur)
            cur = [p]
        else:
            cur.append(p)
    runs.append(cur)
    out = []
    for run in runs:
        out.extend(thin_run(run, eps))
    return out


def thin_run(run, eps):
    if len(run) <= 2:
        return list(run)
    kept = [run[0]]
    i0, j = 0, 1
    lo, hi = -math.inf, math.inf
    while j < len(run):
        t0, v0 = run[i0]
        tj, vj = run[j]
        dt = tj - t0
        s = (vj - v0) / dt
        if lo <= s <= hi:
            lo = max(lo, (vj - eps - v0) / dt)
            hi = min(hi, (vj + eps - v0) / dt)
            j += 1
        else:
            i0 = j - 1                      # the last endpoint that worked
            kept.append(run[i0])
            lo, hi = -math.inf, math.inf
    if kept[-1] is not run[-1]:
        kept.append(run[-1])
    return kept


# ----------------------------------------------------------------- output ---

def compile_tracks(root, T, rate, eps=1e-6):
    """{parameter: [(t_ns, value), ...]} for every parameter used."""
    atoms = collect_atoms(root)
    fl = frames(T, rate)
    tracks = {}
    for param in sorted({x.param for x in atoms}):
        mine = [x for x in atoms if x.param == param]
        tracks[param] = thin(sample_track(mine, T, fl), eps)
    return tracks
