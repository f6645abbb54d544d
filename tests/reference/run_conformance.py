#!/usr/bin/env python3
"""Run the reference implementation over the conformance suite.

    python3 run_conformance.py [CASES_DIR] [-v]

Prints one line per failing case and `N passed, M failed` last; exits 1 on
any failure.
"""
import glob
import json
import os
import sys
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import compare                                  # noqa: E402
from mimic_ref import compile_json, timeline_json   # noqa: E402

DEFAULT_CASES = os.path.join(HERE, '..', 'conformance', 'cases')


def run_case(mimic_path):
    base = mimic_path[:-len('.mimic')]
    diffs = []
    with open(base + '.tracks.json') as f:
        want_tracks = json.load(f)
    with open(base + '.timeline.json') as f:
        want_timeline = json.load(f)
    got_tracks = compile_json(mimic_path, '60')
    diffs += ['tracks: ' + d for d in compare.compare_tracks(got_tracks, want_tracks)]
    got_timeline = timeline_json(mimic_path)
    diffs += ['timeline: ' + d for d in compare.compare_timeline(got_timeline, want_timeline)]
    return diffs


def main(argv):
    verbose = '-v' in argv
    args = [a for a in argv[1:] if a != '-v']
    cases_dir = args[0] if args else DEFAULT_CASES
    passed = failed = 0
    for path in sorted(glob.glob(os.path.join(cases_dir, '*.mimic'))):
        name = os.path.basename(path)[:-len('.mimic')]
        try:
            diffs = run_case(path)
        except Exception as e:      # noqa: BLE001 - report and go on
            diffs = ['exception: %r' % e]
            if verbose:
                traceback.print_exc()
        if diffs:
            failed += 1
            print('FAIL %s' % name)
            for d in diffs[:(10 if verbose else 3)]:
                print('    ' + d)
        else:
            passed += 1
            if verbose:
                print('ok   %s' % name)
    print('%d passed, %d failed' % (passed, failed))
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
