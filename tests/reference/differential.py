#!/usr/bin/env python3
"""Differential test: the product compiler against the reference.

    python3 differential.py --mimic PATH_TO_MIMIC --count N --seed S [--keep DIR]

Generates N random valid programs (gen_programs.py) in a temporary folder,
runs `MIMIC compile FILE --rate 60` and `MIMIC timeline FILE --format json`,
runs the reference (mimic_ref.py, in process), compares (compare.py) and
prints every mismatch.  With --keep DIR, each failing program (with its .xpr
files and both outputs) is copied to DIR.  The last line is
`N passed, M failed`; the exit status is 1 on any failure.

--mimic may be a command line, e.g. --mimic "python3 mimic_ref.py" to check
the harness with the reference against itself.
"""
import argparse
import glob
import json
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import compare                                      # noqa: E402
import gen_programs                                 # noqa: E402
from mimic_ref import compile_json, timeline_json   # noqa: E402


def run_product(cmd, args, timeout):
    """Run the product; returns (decoded JSON or None, error text)."""
    try:
        p = subprocess.run(cmd + args, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, 'timed out after %ss' % timeout
    except OSError as e:
        return None, 'cannot run: %s' % e
    if p.returncode != 0:
        return None, 'exit %d: %s' % (p.returncode, p.stderr.strip()[:2000])
    try:
        return json.loads(p.stdout), ''
    except ValueError as e:
        return None, 'bad JSON (%s): %s' % (e, p.stdout[:300])


def check_program(cmd, path, timeout, rate='60'):
    """All differences between product and reference for one program."""
    diffs, outputs = [], {}
    ref_tracks, ref_timeline = compile_json(path, rate), timeline_json(path)
    outputs['ref.tracks.json'], outputs['ref.timeline.json'] = ref_tracks, ref_timeline
    got, err = run_product(cmd, ['compile', path, '--rate', rate], timeout)
    if got is None:
        diffs.append('compile: ' + err)
    else:
        outputs['product.tracks.json'] = got
        diffs += ['tracks: ' + d for d in compare.compare_tracks(got, ref_tracks, rate=rate)]
    got, err = run_product(cmd, ['timeline', path, '--format', 'json'], timeout)
    if got is None:
        diffs.append('timeline: ' + err)
    else:
        outputs['product.timeline.json'] = got
        diffs += ['timeline: ' + d for d in compare.compare_timeline(got, ref_timeline)]
    return diffs, outputs


def keep_failure(keep, path, outputs):
    os.makedirs(keep, exist_ok=True)
    base = path[:-len('.mimic')]
    for f in [path] + glob.glob(base + '_x*.xpr'):
        shutil.copy(f, keep)
    name = os.path.basename(base)
    for suffix, obj in outputs.items():
        with open(os.path.join(keep, '%s.%s' % (name, suffix)), 'w') as f:
            json.dump(obj, f, indent=1 if 'timeline' in suffix else None)


def main(argv=None):
    ap = argparse.ArgumentParser(description='differential test against the reference')
    ap.add_argument('--mimic', required=True, help='the product binary (or a command line)')
    ap.add_argument('--count', type=int, default=100)
    ap.add_argument('--seed', default='1')
    ap.add_argument('--keep', help='copy failing programs and outputs to this folder')
    ap.add_argument('--timeout', type=float, default=60)
    ap.add_argument('--rate', default='60', help='frame rate for both compilers and the comparison')
    args = ap.parse_args(argv)
    cmd = shlex.split(args.mimic)
    if len(cmd) == 1 and not os.path.exists(cmd[0]) and not shutil.which(cmd[0]):
        print('no such program: %s' % cmd[0], file=sys.stderr)
        return 2
    t0 = time.time()
    passed = failed = 0
    with tempfile.TemporaryDirectory(prefix='mimic-diff-') as tmp:
        paths = gen_programs.generate(args.seed, args.count, tmp)
        for path in paths:
            name = os.path.basename(path)
            diffs, outputs = check_program(cmd, path, args.timeout, args.rate)
            if diffs:
                failed += 1
                print('MISMATCH %s (seed %s)' % (name, args.seed))
                for d in diffs[:8]:
                    print('    ' + d)
                if args.keep:
                    keep_failure(args.keep, path, outputs)
            else:
                passed += 1
    print('(%.1f s)' % (time.time() - t0))
    print('%d passed, %d failed' % (passed, failed))
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
