#!/usr/bin/env python3
"""MIMIC reference implementation (for differential testing).

    python3 mimic_ref.py compile FILE [--rate R] [--tolerance EPS] [--define N=V]
    python3 mimic_ref.py timeline FILE [--define N=V]

Valid programs without a profile only: every name that is not a definition
is a parameter, rest 0, no clamping.  Written straight from the spec
(docs/spec/mimic-language.md in the repository); see NOTES.md for the subtle
points.
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from mimic_syntax import MimicError, parse          # noqa: E402
from mimic_model import build, preorder, exact, NS  # noqa: E402
from mimic_eval import compile_tracks               # noqa: E402


def load(path, constants=None):
    with open(path, 'rb') as f:
        src = f.read().decode('utf-8')
    prog = parse(src)
    return build(prog, os.path.dirname(os.path.abspath(path)), constants)


def seconds(ns):
    return ns / NS          # correctly rounded: int / int


def rate_json(text):
    r = exact(text)
    return int(r) if r.denominator == 1 else float(text)


def compile_json(path, rate='60', tolerance=1e-6, constants=None):
    """The tracks JSON object (spec 8) of a program file."""
    root, T = load(path, constants)
    R = exact(rate)
    if R <= 0:
        raise MimicError('rate must be positive')
    tracks = compile_tracks(root, T, R, tolerance)
    return {'duration': seconds(T), 'rate': rate_json(rate),
            'tracks': {p: [[seconds(t), v] for t, v in pairs]
                       for p, pairs in tracks.items()}}


def timeline_json(path, constants=None):
    """The timeline: every action and group in pre-order of the expanded program."""
    root, _ = load(path, constants)
    return [{'kind': n.kind,
             'parameter': n.param,
             'line_start': n.line_start,
             'line_end': n.line_end,
             'start': seconds(n.start),
             'end': seconds(n.end)} for n in preorder(root)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    ap.add_argument('command', choices=('compile', 'timeline'))
    ap.add_argument('file')
    ap.add_argument('--rate', default='60')
    ap.add_argument('--tolerance', type=float, default=1e-6)
    ap.add_argument('--format', default='json', choices=('json',))
    ap.add_argument('--define', action='append', default=[])
    args = ap.parse_args(argv)
    constants = {}
    for d in args.define:
        name, _, value = d.partition('=')
        constants[name] = value
    try:
        if args.command == 'compile':
            out = json.dumps(compile_json(args.file, args.rate, args.tolerance, constants))
        else:
            out = json.dumps(timeline_json(args.file, constants), indent=1)
    except MimicError as e:
        print('error: %s' % e, file=sys.stderr)
        return 1
    print(out)
    return 0


if __name__ == '__main__':
    sys.exit(main())
