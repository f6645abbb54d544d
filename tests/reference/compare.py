#!/usr/bin/env python3
"""Compare two MIMIC outputs the way the conformance README says.

    python3 compare.py tracks A.json B.json
    python3 compare.py timeline A.json B.json

Exit 0 when they agree, 1 (printing the first differences) when not.
As a module: compare_tracks(a, b) / compare_timeline(a, b) take the decoded
JSON and return a list of difference messages (empty when they agree).
"""
import bisect
import json
import sys

VALUE_TOL = 1e-5
TIME_TOL = 1e-9
SAME_INSTANT = 0.5e-9     # stamps less than half a nanosecond apart are one instant
FRAME_RATE = 60


class Curve:
    """A track read as piecewise-linear with jumps: pairs at one instant are
    (left limit, ..., value)."""

    def __init__(self, pairs):
        self.t, self.left, self.value = [], [], []
        for t, v in pairs:
            if self.t and abs(t - self.t[-1]) < SAME_INSTANT:
                self.value[-1] = v
            else:
                self.t.append(t)
                self.left.append(v)
                self.value.append(v)

    def at(self, x):
        """(left limit, value) at x."""
        ts = self.t
        if not ts:
            return (float('nan'),) * 2
        i = bisect.bisect_left(ts, x - SAME_INSTANT)
        if i < len(ts) and abs(ts[i] - x) < SAME_INSTANT:
            return self.left[i], self.value[i]
        if i == 0:
            return self.left[0], self.left[0]
        if i == len(ts):
            return self.value[-1], self.value[-1]
        t0, v0, t1, v1 = ts[i - 1], self.value[i - 1], ts[i], self.left[i]
        v = v0 + (v1 - v0) * (x - t0) / (t1 - t0)
        return v, v


def frame_times(T, rate=FRAME_RATE):
    """Frame instants round(k·1e9/rate) in [0, T]; `rate` may be a decimal string."""
    from fractions import Fraction
    from math import floor
    rate = Fraction(str(rate))
    out, k = [], 0
    Tns = round(T * 1e9)
    while True:
        n = floor(Fraction(k * 10 ** 9) / rate + Fraction(1, 2))   # k >= 0
        if n > Tns:
            return out
        out.append(n / 1e9)
        k += 1


def compare_tracks(a, b, max_diffs=10, rate=FRAME_RATE):
    diffs = []
    if abs(a['duration'] - b['duration']) > TIME_TOL:
        diffs.append('duration %r != %r' % (a['duration'], b['duration']))
    pa, pb = set(a['tracks']), set(b['tracks'])
    if pa != pb:
        diffs.append('parameters differ: only in A %s, only in B %s'
                     % (sorted(pa - pb), sorted(pb - pa)))
    T = min(a['duration'], b['duration'])
    frames = frame_times(T, rate)
    for p in sorted(pa & pb):
        ca, cb = Curve(a['tracks'][p]), Curve(b['tracks'][p])
        xs = sorted(set(frames) | set(ca.t) | set(cb.t))
        for x in xs:
            la, va = ca.at(x)
            lb, vb = cb.at(x)
            bad = []
            if not abs(va - vb) <= VALUE_TOL:
                bad.append('value %r vs %r' % (va, vb))
            if not abs(la - lb) <= VALUE_TOL:
                bad.append('left limit %r vs %r' % (la, lb))
            if bad:
                diffs.append('%s at t=%.9f: %s' % (p, x, '; '.join(bad)))
                if len(diffs) >= max_diffs:
                    return diffs
    return diffs


def compare_timeline(a, b, max_diffs=10):
    diffs = []
    if len(a) != len(b):
        diffs.append('timeline lengths %d != %d' % (len(a), len(b)))
    for i, (x, y) in enumerate(zip(a, b)):
        bad = [k for k in ('kind', 'parameter', 'line_start', 'line_end') if x.get(k) != y.get(k)]
        bad += [k for k in ('start', 'end') if not abs(x[k] - y[k]) <= TIME_TOL]
        if bad:
            diffs.append('entry %d: %s: %s vs %s' % (
                i, ', '.join(bad), json.dumps(x, sort_keys=True), json.dumps(y, sort_keys=True)))
            if len(diffs) >= max_diffs:
                break
    return diffs


def main(argv):
    if len(argv) != 4 or argv[1] not in ('tracks', 'timeline'):
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[2]) as f:
        a = json.load(f)
    with open(argv[3]) as f:
        b = json.load(f)
    diffs = (compare_tracks if argv[1] == 'tracks' else compare_timeline)(a, b)
    for d in diffs:
        print(d)
    return 1 if diffs else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
