"""MIMIC reference: tokenizer (spec section 1) and parser (spec section 2).

Only valid programs are the target; any problem raises MimicError.  The parse
tree keeps what later stages need: names, parameter texts and 1-based lines.
"""
import re


class MimicError(Exception):
    """An error in the program (the reference does no recovery)."""


# ---------------------------------------------------------------- tokens ----

NUMBER_RE = re.compile(r'[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?')
IDENT_RE = re.compile(r'[A-Za-z_][A-Za-z0-9_]*')
PUNCT = set('{}[]<>(),;=')
KEYWORDS = {'main', 'def', 'defxpr'}


class Token:
    __slots__ = ('kind', 'text', 'line')

    def __init__(self, kind, text, line):
        self.kind = kind    # 'ident', 'number', 'string', 'kw', or the punct char
        self.text = text    # raw text (string tokens: the unescaped content)
        self.line = line    # 1-based line of the token's first character

    def __repr__(self):
        return 'Token(%s,%r,%d)' % (self.kind, self.text, self.line)


def tokenize(src):
    """Split source text into tokens.  Lines: LF ends a line (so CRLF counts
    once); a lone CR is whitespace like any other."""
    toks = []
    i, n, line = 0, len(src), 1
    while i < n:
        c = src[i]
        if c == '\n':
            line += 1
            i += 1
        elif c in ' \t\r':
            i += 1
        elif src.startswith('//', i):
            j = src.find('\n', i)
            i = n if j < 0 else j
        elif src.startswith('/*', i):
            j = src.find('*/', i + 2)
            if j < 0:
                raise MimicError('line %d: unterminated block comment' % line)
            line += src.count('\n', i, j)
            i = j + 2
        elif c == '"':
            j, out = i + 1, []
            while True:
                if j >= n or src[j] == '\n':
                    raise MimicError('line %d: unterminated string' % line)
                if src[j] == '\\':
                    if j + 1 < n and src[j + 1] in '"\\':
                        out.append(src[j + 1])
                        j += 2
                        continue
                    raise MimicError('line %d: bad escape in string' % line)
                if src[j] == '"':
                    break
                out.append(src[j])
                j += 1
            toks.append(Token('string', ''.join(out), line))
            i = j + 1
        elif c in PUNCT:
            toks.append(Token(c, c, line))
            i += 1
        else:
            m = NUMBER_RE.match(src, i)
            if m:
                toks.append(Token('number', m.group(0), line))
                i = m.end()
                continue
            m = IDENT_RE.match(src, i)
            if m:
                word = m.group(0)
                toks.append(Token('kw' if word in KEYWORDS else 'ident', word, line))
                i = m.end()
                continue
            raise MimicError('line %d: unexpected character %r' % (line, c))
    return toks


# ------------------------------------------------------------ parse tree ----

class Param:
    """`name`, `name=NUMBER` or `name=IDENT` inside < >."""
    __slots__ = ('name', 'value', 'symbolic', 'line')

    def __init__(self, name, value, symbolic, line):
        self.name, self.value, self.symbolic, self.line = name, value, symbolic, line


class Group:
    """`{ ... }` (kind 'sequence') or `[ ... ]` (kind 'parallel')."""

    def __init__(self, kind, children, line_start, line_end):
        self.kind, self.children = kind, children
        self.line_start, self.line_end = line_start, line_end


class Action:
    """One action of a group.
    form 'call'   : IDENT [params] ;          (generated action or macro use)
    form 'keys'   : IDENT [params] ( t.. ; v.. ; )
    form 'group'  : [params] group
    """

    def __init__(self, form, name, params, line_start, line_end,
                 group=None, times=None, values=None):
        self.form, self.name, self.params = form, name, params
        self.line_start, self.line_end = line_start, line_end
        self.group, self.times, self.values = group, times, values


class Program:
    def __init__(self):
        self.defs = {}          # name -> ('def', Group) | ('defxpr', path text)
        self.def_order = []
        self.main_params = []
        self.main_group = None
        self.main_line = None   # line of main's '<', or of its bracket


class Parser:
    def __init__(self, toks):
        self.toks, self.i = toks, 0

    def peek(self, k=0):
        j = self.i + k
        return self.toks[j] if j < len(self.toks) else None

    def next(self):
        t = self.peek()
        if t is None:
            raise MimicError('unexpected end of file')
        self.i += 1
        return t

    def expect(self, kind):
        t = self.next()
        if t.kind != kind:
            raise MimicError('line %d: expected %r, found %r' % (t.line, kind, t.text))
        return t

    def at(self, kind, k=0):
        t = self.peek(k)
        return t is not None and t.kind == kind

    def program(self):
        prog = Program()
        while self.at('kw') and self.peek().text in ('def', 'defxpr'):
            kw = self.next().text
            name = self.expect('ident').text
            if name in prog.defs:
                raise MimicError('%s defined twice' % name)
            if kw == 'def':
                prog.defs[name] = ('def', self.group())
            else:
                prog.defs[name] = ('defxpr', self.expect('string').text)
                if self.at(';'):
                    self.next()
            prog.def_order.append(name)
        t = self.next()
        if t.kind != 'kw' or t.text != 'main':
            raise MimicError('line %d: expected main' % t.line)
        if self.at('<'):
            prog.main_line = self.peek().line
            prog.main_params = self.params()
        else:
            prog.main_line = self.peek().line if self.peek() else t.line
        prog.main_group = self.group()
        if self.peek() is not None:
            raise MimicError('line %d: unexpected text after main' % self.peek().line)
        return prog

    def group(self):
        t = self.next()
        if t.kind not in ('{', '['):
            raise MimicError('line %d: expected a group, found %r' % (t.line, t.text))
        close = '}' if t.kind == '{' else ']'
        children = []
        while not self.at(close):
            if self.peek() is None:
                raise MimicError('line %d: unclosed group' % t.line)
            children.append(self.action())
        end = self.next()
        if not children:
            raise MimicError('line %d: empty group' % t.line)
        return Group('sequence' if close == '}' else 'parallel', children, t.line, end.line)

    def params(self):
        self.expect('<')
        out = []
        while True:
            name = self.expect('ident')
            if self.at('='):
                self.next()
                v = self.next()
                if v.kind not in ('number', 'ident'):
                    raise MimicError('line %d: bad parameter value %r' % (v.line, v.text))
                out.append(Param(name.text, v.text, v.kind == 'ident', name.line))
            else:
                out.append(Param(name.text, None, False, name.line))
            if self.at(','):
                self.next()
                continue
            self.expect('>')
            return out

    def action(self):
        first = self.peek()
        if first.kind == 'ident':
            self.next()
            params = self.params() if self.at('<') else []
            if self.at('('):
                self.next()
                times = []
                while self.at('number'):
                    times.append(self.next().text)
                self.expect(';')
                values = []
                while self.at('number'):
                    values.append(self.next().text)
                self.expect(';')
                end = self.expect(')')
                return Action('keys', first.text, params, first.line, end.line,
                              times=times, values=values)
            end = self.expect(';')
            return Action('call', first.text, params, first.line, end.line)
        params = self.params() if self.at('<') else []
        g = self.group()
        return Action('group', None, params, first.line, g.line_end, group=g)


def parse(src):
    if src.startswith('\ufeff'):
        src = src[1:]
    return Parser(tokenize(src)).program()
