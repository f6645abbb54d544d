#!/usr/bin/env python3
"""Generate random VALID MIMIC programs (no profile) for differential testing.

    python3 gen_programs.py --seed S --count N --out DIR

Writes DIR/prog_NNNN.mimic (and DIR/prog_NNNN_xK.xpr expression files).
Every program is checked with the reference implementation (it must compile
and stay small); a candidate that does not is replaced by a new one drawn
from the same seed, so the output depends only on --seed and --count.
"""
import argparse
import os
import random
import sys
from decimal import Decimal

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from mimic_syntax import MimicError     # noqa: E402

NAME_POOL = ['jaw', 'eyelid_left', 'eyelid_right', 'mouth_smile', 'brow_up',
             'head_rot_x', 'sin', 'left', 'main_x', 'connect', 'in', 'exp', 'Defxpr']
SHAPES = ['linear', 'sin', 'log', 'exp']
BLENDS = ['add', 'average', 'overwrite']
MAX_T = 300.0
MAX_PAIRS = 60000


def D(x):
    return Decimal(str(x))


class Gen:
    def __init__(self, rng, name):
        self.r = rng
        self.name = name
        self.params = rng.sample(NAME_POOL, rng.randint(1, 4))
        self.n_macros = rng.choice([0, 0, 1, 2, 3])
        self.n_xpr = rng.choice([0, 0, 1, 2])
        self.macros_used = set()
        self.hint = None            # a parameter to prefer (the one a connect fades)
        self.xpr_files = {}

    # ------------------------------------------------------------ numbers --
    def chance(self, p):
        return self.r.random() < p

    def time(self, lo=0.0, hi=5.0, zero=0.1):
        """A non-negative time as a Decimal, in one of several styles."""
        r = self.r
        if self.chance(zero):
            return D(0)
        k = r.random()
        if k < 0.45:
            return D(round(r.uniform(lo, hi), 2)) or D('0.5')
        if k < 0.6:
            return D(round(r.uniform(lo, hi), 1)) or D(1)
        if k < 0.7:     # on a frame, written to the nanosecond
            return D(round(round(r.uniform(lo, hi) * 60) / 60, 9))
        if k < 0.8:     # digits below the nanosecond, sometimes an exact half
            d = D(round(r.uniform(lo, hi), 10))
            return d if self.chance(0.5) else d.quantize(D('1e-9')) + D('5e-10')
        if k < 0.9:
            return D(round(r.uniform(lo, hi), 12))
        return D(r.randint(max(int(lo), 1), max(int(hi), 1)))

    def signed_time(self, hi=3.0):
        d = self.time(0, hi, zero=0.2)
        return -d if self.chance(0.35) else d

    def fmt(self, d):
        """Write a Decimal as a NUMBER, sometimes in unusual spellings."""
        s = format(d.normalize(), 'f') if d == d.to_integral() else format(d, 'f')
        k = self.r.random()
        if k < 0.04 and '.' not in s:
            return s + '.'
        if k < 0.08 and s.startswith('0.'):
            return s[1:]
        if k < 0.1 and s.startswith('-0.'):
            return '-' + s[2:]
        if k < 0.12 and not s.startswith('-'):
            return '+' + s
        if k < 0.14 and d != 0:
            m = format(d * 10, 'f')
            return (m.rstrip('0').rstrip('.') if '.' in m else m) + 'e-1'
        return s

    def value(self):
        v = D(round(self.r.uniform(-1, 1), self.r.choice([1, 2, 3])))
        return self.fmt(v)

    def param(self):
        if self.hint and self.chance(0.7):
            return self.hint
        return self.r.choice(self.params)

    # ------------------------------------------------------------- params --
    def plist(self, items):
        self.r.shuffle(items)
        sep = self.r.choice([',', ', ', ' ,', ','])
        return '<' + sep.join(items) + '>'

    def add_common(self, items, shape=0.4, blend=0.3):
        if self.chance(shape):
            items.append(self.r.choice(SHAPES))
        if self.chance(blend):
            items.append(self.r.choice(BLENDS))

    def align(self, items, ctx, allow_right=True, forced_left=None):
        if forced_left is not None:
            items.append('left=' + self.fmt(forced_left))
            return
        k = self.r.random()
        right_ok = allow_right and ctx == 'parallel'
        if k < 0.45:
            return
        word = 'right' if right_ok and k > 0.85 else 'left'
        if self.chance(0.2):
            items.append(word)
        else:
            items.append(word + '=' + self.fmt(self.signed_time()))

    # ------------------------------------------------------------ actions --
    def fade_items(self, ctx, forced_left, expression=False):
        items, info = [], {'connect': False}
        for p, prob in (('in', 0.7), ('hold', 0.6), ('out', 0.7)):
            if self.chance(prob):
                d = self.time(0, 4)
                info[p] = d
                items.append('%s=%s' % (p, self.fmt(d)))
        if not expression or self.chance(0.5):
            items.append('value=' + (self.fmt(D(round(self.r.uniform(0.2, 2), 2)))
                                     if expression else self.value()))
        if self.chance(0.35):
            items.append('connect')
            info['connect'] = True
        self.add_common(items)
        self.align(items, ctx, forced_left=forced_left)
        return items, info

    def fade(self, ctx, forced_left=None):
        items, info = self.fade_items(ctx, forced_left)
        info['param'] = self.param()
        return '%s %s;' % (info['param'], self.plist(items)), info

    def oscillation(self, ctx, elastic_ok, forced_left=None, zero=False):
        r = self.r
        lo = round(r.uniform(-1, 1), 2)
        hi = lo if self.chance(0.05) else round(lo + r.uniform(0.01, 0.6), 3)
        items = ['min=' + self.fmt(D(lo)), 'max=' + self.fmt(D(hi))]
        if self.chance(0.5):
            items.append('freq=' + self.fmt(D(round(r.uniform(0.05, 3), 2))))
        else:
            items.append('period=' + self.fmt(D(round(r.uniform(0.3, 7), r.choice([1, 2, 10])))))
        elastic = elastic_ok and not zero and self.chance(0.5)
        if zero:
            items.append('duration=0')
        elif not elastic:
            items.append('duration=' + self.fmt(self.time(0.1, 8, zero=0.05)))
        self.add_common(items)
        if elastic:     # no right; a small left keeps it before the parallel's end
            if self.chance(0.4):
                items.append(r.choice(['left', 'left=0', 'left=-' + self.fmt(self.time(0, 2)),
                                       'left=' + self.fmt(D(round(r.uniform(0, 0.5), 2)))]))
        else:
            self.align(items, ctx, forced_left=forced_left)
        return '%s %s;' % (self.param(), self.plist(items)), {'elastic': elastic}

    def keyframes(self, ctx, forced_left=None):
        r = self.r
        n = r.randint(2, 6)
        t = D(0) if self.chance(0.6) else self.time(0.1, 2)
        times = [t]
        for _ in range(n - 1):
            t = t if self.chance(0.2) else t + self.time(0.1, 4, zero=0)
            times.append(t)
        if self.chance(0.05):
            times = [times[-1]] * n        # t_1 = t_n: a candidate that is never active
        if times[-1] == 0:
            times = times[:-1] + [D(1)]
        values = [self.value() for _ in range(n)]
        items = []
        self.add_common(items, blend=0.3)
        self.align(items, ctx, forced_left=forced_left)
        head = self.param() + (' ' + self.plist(items) if items else '')
        ts, vs = ' '.join(self.fmt(x) for x in times), ' '.join(values)
        if self.chance(0.3):
            return '%s ( %s;\n    %s; )' % (head, ts, vs), {}
        return '%s (%s; %s;)' % (head, ts, vs), {}

    def macro_use(self, ctx, below, forced_left=None):
        name = 'm%d' % self.r.randrange(below)
        self.macros_used.add(name)
        items = []
        self.add_common(items)
        self.align(items, ctx, forced_left=forced_left)
        return name + (' ' + self.plist(items) if items else '') + ';', {}

    def expression_use(self, ctx, forced_left=None):
        items, info = self.fade_items(ctx, forced_left, expression=True)
        name = 'x%d' % self.r.randrange(self.n_xpr)
        return name + (' ' + self.plist(items) if items else '') + ';', info

    # ------------------------------------------------------------- groups --
    def action(self, ctx, depth, macros_below, elastic_ok, forced_left=None, must_last=False):
        r = self.r
        k = r.random()
        if k < 0.12 and depth < 4:
            items = []
            self.add_common(items, shape=0.35, blend=0.35)
            self.align(items, ctx, forced_left=forced_left)
            return self.group(depth + 1, macros_below, items), {}
        if k < 0.2 and macros_below:
            return self.macro_use(ctx, macros_below, forced_left)
        if k < 0.27 and self.n_xpr:
            return self.expression_use(ctx, forced_left)
        if k < 0.55:
            return self.fade(ctx, forced_left)
        if k < 0.75:
            return self.oscillation(ctx, elastic_ok, forced_left, zero=self.chance(0.05))
        return self.keyframes(ctx, forced_left)

    def group(self, depth, macros_below, items=None):
        r = self.r
        kind = r.choice(['sequence', 'parallel'])
        ctx = kind
        n = r.randint(1, 4)
        kids, prev, has_fixed = [], {}, False
        for i in range(n):
            forced = None
            if kind == 'sequence' and prev.get('connect') and self.chance(0.4):
                # land the next action exactly on (or just around) the fade-out edge
                out = prev.get('out', D(0))
                forced = -out + r.choice([D(0), D(0), D('1e-9'), D('-1e-9'),
                                          -prev.get('hold', D(0))])
            elif self.chance(0.05):
                forced = -self.time(4, 8, zero=0)    # may end before the group starts
            text, prev = self.action(ctx, depth, macros_below,
                                     elastic_ok=(kind == 'parallel' and (has_fixed or i < n - 1)),
                                     forced_left=forced)
            if not prev.get('elastic'):
                has_fixed = True
            kids.append(text)
            self.hint = prev.get('param') if prev.get('connect') else None
            if self.hint and self.chance(0.15):   # a zero-length action to skip over
                kids.append(self.r.choice([
                    '%s <min=0,max=1,freq=1,duration=0>;',
                    '%s <value=0.5>;', '%s (0.5 0.5; 0.1 0.2;)', '%s (0 0; 1 -1;)'])
                    % self.hint)
        if kind == 'parallel' and not has_fixed:
            kids.append(self.fade(ctx)[0])
        open_, close = ('{', '}') if kind == 'sequence' else ('[', ']')
        head = (self.plist(items) + ' ' if items else '') + open_
        if len(kids) <= 3 and all('\n' not in k for k in kids) and self.chance(0.15):
            return '%s %s %s' % (head, ' '.join(kids), close)
        body = []
        for k in kids:
            body.append('  ' + k.replace('\n', '\n  '))
            if self.chance(0.08):
                body.append(r.choice(['  // a comment', '  /* a block\n     comment */']))
        return '\n'.join([head] + body + [close])

    # ------------------------------------------------------------ program --
    def xpr_text(self):
        r = self.r
        lines = ['# generated expression'] if self.chance(0.7) else []
        names = r.sample(self.params + ['jaw'] * ('jaw' not in self.params),
                         r.randint(0, min(3, len(self.params))))
        for p in names:
            line = '%s %s' % (p, self.value())
            if self.chance(0.15):
                line += r.choice(['  # level', ' // level'])
            lines.append(line)
            if self.chance(0.1):
                lines.append('')
        text = '\n'.join(lines) + ('\n' if self.chance(0.8) else '')
        if self.chance(0.1):
            text = '\ufeff' + text
        return text

    def program(self):
        r = self.r
        out = ['// generated by gen_programs.py, %s' % self.name]
        for k in range(self.n_xpr):
            fname = '%s_x%d.xpr' % (self.name, k)
            self.xpr_files[fname] = self.xpr_text()
            out.append('defxpr x%d "%s"%s' % (k, fname, r.choice(['', ';'])))
        defs = []
        for i in range(self.n_macros):
            defs.append('def m%d %s' % (i, self.group(2, i)))
        r.shuffle(defs)
        out.extend(defs)
        items = []
        if self.chance(0.4):
            items.append('left=' + self.fmt(self.signed_time(4)))
        self.add_common(items, shape=0.25, blend=0.25)
        main_items = (self.plist(items) + ' ') if items else ''
        out.append('main ' + main_items + self.group(1, self.n_macros))
        text = '\n'.join(out) + '\n'
        if self.chance(0.2):
            text = text.replace('\n', '\r\n')
        return text


def validate(path):
    """The program must compile with the reference and stay small."""
    from mimic_ref import compile_json, timeline_json
    try:
        res = compile_json(path, '60')
        timeline_json(path)
    except MimicError:
        return False
    if res['duration'] > MAX_T or not res['tracks']:
        return False
    return sum(len(v) for v in res['tracks'].values()) <= MAX_PAIRS


def generate(seed, count, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for i in range(count):
        name = 'prog_%04d' % i
        for attempt in range(1000):
            g = Gen(random.Random('%s/%d/%d' % (seed, i, attempt)), name)
            text = g.program()
            for f in os.listdir(out_dir):
                if f.startswith(name + '_x') and f.endswith('.xpr'):
                    os.remove(os.path.join(out_dir, f))
            for fname, xtext in g.xpr_files.items():
                with open(os.path.join(out_dir, fname), 'w', encoding='utf-8', newline='') as f:
                    f.write(xtext.replace('\n', '\r\n') if '\r\n' in text else xtext)
            path = os.path.join(out_dir, name + '.mimic')
            with open(path, 'w', encoding='utf-8', newline='') as f:
                f.write(text)
            if validate(path):
                break
        else:
            raise RuntimeError('no valid program for %s' % name)
        paths.append(path)
    return paths


def main(argv=None):
    ap = argparse.ArgumentParser(description='generate random valid MIMIC programs')
    ap.add_argument('--seed', default='1')
    ap.add_argument('--count', type=int, default=20)
    ap.add_argument('--out', required=True)
    args = ap.parse_args(argv)
    for p in generate(args.seed, args.count, args.out):
        print(p)


if __name__ == '__main__':
    main()
