"""MIMIC reference: names, macros, expressions, parameters (spec 3-4) and
timing (spec 5).

The parse tree is expanded into a tree of Nodes (macro uses and expression
uses expanded in place), with every inherited shape/blend resolved, and then
laid out with exact integer nanoseconds.
"""
import os
from decimal import Decimal
from fractions import Fraction

from mimic_syntax import MimicError, IDENT_RE, NUMBER_RE

NS = 10 ** 9
I64 = 2 ** 63 - 1

SHAPES = ('linear', 'sin', 'log', 'exp')
BLENDS = ('add', 'average', 'overwrite')
FADE_P = ('in', 'hold', 'out', 'value', 'connect')
OSC_P = ('min', 'max', 'freq', 'period', 'duration')
FLAGS = ('connect',) + SHAPES + BLENDS          # take no value
OPTIONAL = ('left', 'right')                    # value optional (default 0)


# ---------------------------------------------------------------- numbers ---

def exact(text):
    """The exact rational value of a NUMBER text (never via binary float)."""
    return Fraction(Decimal(text))


def round_half_away(x):
    """Nearest integer to the Fraction x, halves away from zero."""
    if x >= 0:
        return (x + Fraction(1, 2)).__floor__()
    return -((-x + Fraction(1, 2)).__floor__())


def to_ns(text):
    """A NUMBER used as a time: rounded to the nearest nanosecond."""
    n = round_half_away(exact(text) * NS)
    if abs(n) > I64:
        raise MimicError('time %s out of range' % text)
    return n


def check_range(n, what):
    if abs(n) > I64:
        raise MimicError('instant out of range at %s' % what)
    return n


# ------------------------------------------------------------------ nodes ---

class Node:
    """One entry of the expanded program (and of the timeline).

    kind: sequence, parallel, fade, oscillation, keyframes, macro, expression.
    left/right: ns or None.  start/end: ns after layout.
    """

    def __init__(self, kind, line_start, line_end, param=None):
        self.kind, self.param = kind, param
        self.line_start, self.line_end = line_start, line_end
        self.left = self.right = None
        self.children = []
        self.start = self.end = None
        self.elastic = False

    @property
    def lshift(self):
        return self.left or 0


class Params:
    """The parameters of one `< >` list, checked against what the position allows."""

    def __init__(self, plist, allowed, where, constants):
        self.vals, self.shape, self.blend = {}, None, None
        for p in plist:
            n = p.name
            if n in SHAPES:
                if p.value is not None or self.shape:
                    raise MimicError('line %d: bad shape %s' % (p.line, n))
                self.shape = n
            elif n in BLENDS:
                if p.value is not None or self.blend:
                    raise MimicError('line %d: bad blending mode %s' % (p.line, n))
                self.blend = n
            else:
                if n in self.vals:
                    raise MimicError('line %d: %s given twice' % (p.line, n))
                if n not in allowed:
                    raise MimicError('line %d: %s not allowed on %s' % (p.line, n, where))
                if n in FLAGS:
                    if p.value is not None:
                        raise MimicError('line %d: %s takes no value' % (p.line, n))
                    self.vals[n] = True
                    continue
                v = p.value
                if v is None:
                    if n not in OPTIONAL:
                        raise MimicError('line %d: %s needs a value' % (p.line, n))
                    v = '0'
                elif p.symbolic:
                    if v not in constants:
                        raise MimicError('line %d: unknown constant %s' % (p.line, v))
                    v = constants[v]
                self.vals[n] = v
        if 'left' in self.vals and 'right' in self.vals:
            raise MimicError('both left and right on one action')

    def has(self, n):
        return n in self.vals

    def ns(self, n):
        return to_ns(self.vals[n]) if n in self.vals else None

    def nonneg_ns(self, n):
        if n not in self.vals:
            return 0
        if exact(self.vals[n]) < 0:
            raise MimicError('%s must be >= 0' % n)
        return to_ns(self.vals[n])

    def num(self, n, default=None):
        return float(self.vals[n]) if n in self.vals else default


# ------------------------------------------------------------ expressions ---

def read_xpr(path):
    """An expression file: list of (parameter, level) in file order."""
    try:
        with open(path, 'rb') as f:
            text = f.read().decode('utf-8')
    except (OSError, UnicodeDecodeError) as e:
        raise MimicError('cannot read expression file %s: %s' % (path, e))
    if text.startswith('\ufeff'):
        text = text[1:]
    out, seen = [], set()
    for raw in text.split('\n'):
        line = raw
        for mark in ('#', '//'):
            k = line.find(mark)
            if k >= 0:
                line = line[:k]
        words = line.split()
        if not words:
            continue
        if (len(words) != 2 or not IDENT_RE.fullmatch(words[0])
                or not NUMBER_RE.fullmatch(words[1])):
            raise MimicError('malformed line in %s: %r' % (path, raw))
        if words[0] in seen:
            raise MimicError('%s repeated in %s' % (words[0], path))
        seen.add(words[0])
        out.append((words[0], float(words[1])))
    return out


# -------------------------------------------------------------- expansion ---

class Expander:
    def __init__(self, prog, base_dir, constants):
        self.prog, self.base_dir, self.constants = prog, base_dir, constants
        self.stack = []
        self.xpr_cache = {}

    def params(self, plist, allowed, where):
        return Params(plist, allowed, where, self.constants)

    def main(self):
        pr = self.params(self.prog.main_params, ('left',), 'main')
        g = self.prog.main_group
        node = self.group(g, pr.shape, pr.blend, g.line_start, g.line_end)
        node.line_start = self.prog.main_line
        node.left = pr.ns('left')
        return node

    def group(self, g, shape, blend, line_start, line_end):
        node = Node(g.kind, line_start, line_end)
        for a in g.children:
            node.children.append(self.action(a, shape, blend, g.kind))
        return node

    def action(self, a, shape, blend, parent_kind):
        align = ('left',) if parent_kind == 'sequence' else ('left', 'right')
        if a.form == 'group':
            pr = self.params(a.params, align, 'a group')
            node = self.group(a.group, pr.shape or shape, pr.blend or blend,
                              a.line_start, a.line_end)
        elif a.form == 'keys':
            pr = self.params(a.params, align, 'keyframes')
            node = self.keys(a, pr, shape, blend)
        elif a.name in self.prog.defs:
            kind, body = self.prog.defs[a.name]
            if kind == 'def':
                pr = self.params(a.params, align, 'a macro use')
                if a.name in self.stack:
                    raise MimicError('recursive macro %s' % a.name)
                self.stack.append(a.name)
                node = Node('macro', a.line_start, a.line_end)
                node.children = [self.group(body, pr.shape or shape, pr.blend or blend,
                                            body.line_start, body.line_end)]
                self.stack.pop()
            else:
                pr = self.params(a.params, align + FADE_P, 'an expression use')
                node = self.expression(a, body, pr, shape, blend)
        else:
            fade = any(p.name in FADE_P for p in a.params)
            osc = any(p.name in OSC_P for p in a.params)
            if fade == osc:
                raise MimicError('line %d: %s is neither a fade nor an oscillation'
                                 % (a.line_start, a.name))
            if fade:
                pr = self.params(a.params, align + FADE_P, 'a fade')
                if not pr.has('value'):
                    raise MimicError('line %d: a fade needs a value' % a.line_start)
                node = self.fade(a.name, a, pr, pr.num('value'), shape, blend)
            else:
                pr = self.params(a.params, align + OSC_P, 'an oscillation')
                node = self.oscillation(a, pr, shape, blend)
                if node.elastic and parent_kind != 'parallel':
                    raise MimicError('line %d: elastic oscillation outside a parallel'
                                     % a.line_start)
        node.left, node.right = pr.ns('left'), pr.ns('right')
        if node.elastic and node.right is not None:
            raise MimicError('line %d: right on an elastic oscillation' % a.line_start)
        return node

    def fade(self, param, a, pr, value, shape, blend):
        n = Node('fade', a.line_start, a.line_end, param)
        n.I, n.H, n.O = pr.nonneg_ns('in'), pr.nonneg_ns('hold'), pr.nonneg_ns('out')
        n.v = value
        n.connect = pr.has('connect')
        n.shape = pr.shape or shape or 'linear'
        n.blend = pr.blend or blend or 'add'
        return n

    def oscillation(self, a, pr, shape, blend):
        n = Node('oscillation', a.line_start, a.line_end, a.name)
        if not (pr.has('min') and pr.has('max')):
            raise MimicError('line %d: oscillation needs min and max' % a.line_start)
        n.lo, n.hi = pr.num('min'), pr.num('max')
        if exact(pr.vals['min']) > exact(pr.vals['max']):
            raise MimicError('line %d: min > max' % a.line_start)
        if pr.has('freq') == pr.has('period'):
            raise MimicError('line %d: exactly one of freq and period' % a.line_start)
        x = exact(pr.vals['freq'] if pr.has('freq') else pr.vals['period'])
        if x <= 0:
            raise MimicError('line %d: freq/period must be > 0' % a.line_start)
        n.phi = x if pr.has('freq') else 1 / x          # exact Fraction, Hz
        n.elastic = not pr.has('duration')
        n.D = None if n.elastic else pr.nonneg_ns('duration')
        n.shape = pr.shape or shape or 'sin'
        n.blend = pr.blend or blend or 'add'
        return n

    def keys(self, a, pr, shape, blend):
        n = Node('keyframes', a.line_start, a.line_end, a.name)
        if len(a.times) != len(a.values) or len(a.times) < 2:
            raise MimicError('line %d: keyframe counts' % a.line_start)
        ex = [exact(t) for t in a.times]
        if ex[0] < 0 or any(x > y for x, y in zip(ex, ex[1:])):
            raise MimicError('line %d: keyframe times' % a.line_start)
        n.times = [to_ns(t) for t in a.times]
        n.values = [float(v) for v in a.values]
        n.shape = pr.shape or shape or 'linear'
        n.blend = pr.blend or blend or 'add'
        return n

    def expression(self, a, path, pr, shape, blend):
        full = os.path.join(self.base_dir, path)
        if full not in self.xpr_cache:
            self.xpr_cache[full] = read_xpr(full)
        node = Node('expression', a.line_start, a.line_end)
        scale = pr.num('value', 1.0)
        fshape, fblend = pr.shape or shape, pr.blend or blend
        for param, level in self.xpr_cache[full]:
            f = self.fade(param, a, pr, scale * level, fshape, fblend)
            node.children.append(f)
        node.I, node.H, node.O = pr.nonneg_ns('in'), pr.nonneg_ns('hold'), pr.nonneg_ns('out')
        return node


# ----------------------------------------------------------------- timing ---

def place(node, s, rec):
    """Lay `node` out starting at instant s (ns) and return its end.  With
    rec=False nothing is recorded (used to measure a right-aligned child's D,
    which does not depend on where it starts)."""
    check_range(s, 'line %d' % node.line_start)
    k = node.kind
    if k == 'fade' or k == 'expression':
        end = s + node.I + node.H + node.O
        if k == 'expression':
            for f in node.children:
                place(f, s, rec)
    elif k == 'oscillation':
        end = s + node.D
    elif k == 'keyframes':
        end = s + node.times[-1]
    elif k == 'macro':
        end = place(node.children[0], s, rec)
    elif k == 'sequence':
        cursor, end = s, s
        for c in node.children:
            if c.elastic:
                raise MimicError('line %d: elastic child in a sequence' % c.line_start)
            if c.right is not None:
                raise MimicError('line %d: right inside a sequence' % c.line_start)
            cursor = place(c, cursor + c.lshift, rec)
            end = max(end, cursor)
    else:
        end = place_parallel(node, s, rec)
    check_range(end, 'line %d' % node.line_start)
    if rec:
        node.start, node.end = s, end
    return end


def place_parallel(node, s, rec):
    kids = node.children
    fixed = [c for c in kids if not c.elastic and c.right is None]
    righted = [c for c in kids if not c.elastic and c.right is not None]
    elastic = [c for c in kids if c.elastic]
    if not fixed and not righted:
        raise MimicError('line %d: a parallel of only elastic actions' % node.line_start)
    ends = [place(c, s + c.lshift, rec) for c in fixed]
    if ends:
        E = max(ends)
    else:
        E = s + max(place(c, 0, False) for c in righted)
    for c in righted:
        D = place(c, 0, False)
        ends.append(place(c, E + c.right - D, rec))
    end = max(ends + [s])
    for c in elastic:
        a = s + c.lshift
        if a >= end:
            raise MimicError('line %d: elastic left at or beyond the parallel end'
                             % c.line_start)
        if rec:
            c.start, c.end, c.D = a, end, end - a
    return end


def preorder(node):
    yield node
    for c in node.children:
        yield from preorder(c)


def build(prog, base_dir, constants=None):
    """Expand and lay out a parsed program.  Returns (root, T)."""
    ex = Expander(prog, base_dir, constants or {})
    root = ex.main()
    # Errors inside definitions are errors even when a definition is unused:
    # expand and lay out each `def` on its own as well.
    for name in prog.def_order:
        kind, body = prog.defs[name]
        if kind == 'def':
            ex.stack = [name]
            place(ex.group(body, None, None, body.line_start, body.line_end), 0, False)
        else:
            read_xpr(os.path.join(base_dir, body))
    T = place(root, root.lshift, True)
    if T <= 0:
        raise MimicError('program length T = %d ns is not positive' % T)
    return root, T
