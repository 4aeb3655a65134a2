#!/usr/bin/env python3
"""Fit and score the placement classifier (src/local/placement_classifier.cpp) on frame-free
features; docs/research/placement.md shows the results.

    scripts/fit_placement.py --build build --corpus ../shared/data/real --population POP

Dumps the classifier's features at every step event with build/walkcompass_placement_features
(Inria: recorded + 4 re-mounts, seed 1, as `eval --remount 4 --remount-seed 1`; the population:
recorded + 2 re-mounts), then: per-feature separations; centroids fitted on one Inria walker and
scored on the other, both ways, and on the population (never fitted); the centroids fitted on both
walkers (the numbers compiled into the classifier) and their scores. Python 3 standard library.
"""
import argparse, csv, math, os, subprocess, sys, glob

FEATURES = ['wander', 'lgh', 'lg', 'lh', 'hv']  # + 'chord' (may be None)
MIN_WEIGHT = 2.0       # s, as PlacementClassifier::decide (0.5 window)
SCREEN_UP = 0.5        # |up_z| above which a stable phone is in the palm (as the C++)
SCREEN_UP_MIN_HV = 0.0  # ln, screen up: the chord is a limb's only above this hv (as the C++,
                        # screen_up_limb_min_hv; physical, not fitted)


def features(f):
    """The frame-free features, exactly as PlacementClassifier::decide computes them."""
    n = math.sqrt(f['up_x'] ** 2 + f['up_y'] ** 2 + f['up_z'] ** 2)
    return {
        # ln(1 - |mean up|): how far the device-frame up vector wanders (limb swing)
        'wander': math.log(max(1.0 - n, 1e-4)),
        'lg': math.log(max(f['gyro_rms'], 0.05)),
        # ln of the rotation rate across gravity (a limb pitching; turns and head yaw are about it)
        'lgh': math.log(max(math.sqrt(max(f['gyro_rms'] ** 2 - f['gyro_vertical_rms'] ** 2, 0.0)),
                            0.05)),
        'lh': math.log(max(f['accel_horizontal_rms'], 0.05)),
        'hv': math.log(max(f['accel_horizontal_rms'], 0.05) / max(f['accel_vertical_rms'], 0.05)),
        'upz': abs(f['up_z']) / max(n, 1e-9),
        'have_gyro': f['gyro_rms'] > 0.0,
        # ln of the mean chord between the up vectors at successive heel strikes (a limb is at the
        # other end of its swing one step later); None before two strikes
        'chord': math.log(f['step_swing']) if f['step_swing'] > 0.0 else None,
    }


def load(path):
    rows = []
    keys = ['up_x', 'up_y', 'up_z', 'gyro_rms', 'accel_rms', 'peak', 'weight', 'gyro_vertical_rms',
            'accel_vertical_rms', 'accel_horizontal_rms', 'step_swing']
    with open(path) as fh:
        for r in csv.DictReader(fh):
            f = {k: float(r[k]) for k in keys}
            if f['weight'] < MIN_WEIGHT:
                continue
            rows.append({'trace': r['trace'], 'walker': r['walker'], 'placement': r['placement'],
                         'mount': int(r['mount']), 'decided': r['decided'], 'x': features(f)})
    return rows


def klass(placement):
    return 'stable' if placement in ('palm', 'ear') else placement


# The decision (as PlacementClassifier::decide): a limb if the rotation rate across gravity or
# the up vector's chord between successive heel strikes is high, with the screen up the chord
# alone if the acceleration is more horizontal than vertical (stage 1), then a swinging hand
# rather than a pocket if the horizontal share of the
# acceleration plus half the up vector's wander is high (stage 2); a phone that is not on a limb
# is in the palm if its screen faces up, else at the ear (stage 3, not fitted: SCREEN_UP).
def limb_score(x, th):
    w = x['wander'] - th['limb_wander']
    if not x['have_gyro']:
        return w
    g = x['lgh'] - th['limb']
    # screen up: a limb must also swing (a hand held in front turns with the body)
    g = min(g, w) if x['upz'] > SCREEN_UP else g
    if x['chord'] is None:
        return g
    c = x['chord'] - th['limb_chord']
    if x['upz'] > SCREEN_UP:
        # a palm swaying with the stride: its acceleration follows the trunk's vertical bounce
        return min(c, x['hv'] - SCREEN_UP_MIN_HV)
    return max(g, c)


def swing_score(x):
    return x['hv'] + 0.5 * x['wander']


def _accuracies(rows, key, thr, neg, pos):
    a = {}
    for r in rows:
        c = klass(r['placement'])
        if c not in neg + pos:
            continue
        n, k = a.get(c, (0, 0))
        a[c] = (n + 1, k + ((key(r['x']) > thr) == (c in pos)))
    return {c: k / n for c, (n, k) in a.items()}


def _threshold(rows, key, neg, pos):
    """The threshold that maximises the smaller of the classes' shares called right."""
    vals = sorted(key(r['x']) for r in rows)
    cands = vals[::max(1, len(vals) // 1000)]
    return max(cands, key=lambda t: min(_accuracies(rows, key, t, neg, pos).values()))


def fit(rows):
    rows = [r for r in rows if r['mount'] == 0]  # the invariant features are the same re-mounted
    limb = _threshold(rows, lambda x: x['lgh'], ['stable'], ['pocket', 'swing'])
    swing = _threshold(rows, swing_score, ['pocket'], ['swing'])
    # Without a gyroscope stage 1 takes the wander (ln(1 - |mean up|)).
    wander = _threshold(rows, lambda x: x['wander'], ['stable'], ['pocket', 'swing'])
    # The chord: palm and ear against the pocket (the population's swinging hand has another
    # phase of its swing at the heel strikes; on the recorded walks it is above the pocket's).
    chorded = [r for r in rows if r['x']['chord'] is not None]
    chord = _threshold(chorded, lambda x: x['chord'], ['stable'], ['pocket'])
    return {'limb': limb, 'swing': swing, 'limb_wander': wander, 'limb_chord': chord}, None


def decide(x, th, _unused=None):
    if limb_score(x, th) > 0.0:
        return 'swing' if swing_score(x) > th['swing'] else 'pocket'
    return 'palm' if x['upz'] > SCREEN_UP else 'ear'


def report(rows, called, label):
    """Share of steps called right (called(row) == placement), per placement: recorded, and
    min..max over the mounts."""
    acc = {}
    for r in rows:
        key = (r['placement'], r['mount'])
        n, ok = acc.get(key, (0, 0))
        acc[key] = (n + 1, ok + (called(r) == r['placement']))
    print(f'  {label}')
    for p in sorted({k[0] for k in acc}):
        per = {m: 100.0 * ok / n for (q, m), (n, ok) in acc.items() if q == p}
        rem = [v for m, v in per.items() if m > 0]
        rem_s = f'{min(rem):5.1f}..{max(rem):5.1f}%' if rem else '-'
        print(f'    {p:7s} recorded {per.get(0, float("nan")):5.1f}%   re-mounted {rem_s}')


def score(rows, th, _unused, label):
    report(rows, lambda r: decide(r['x'], th), label)


def baseline(rows, label):
    """The classifier as built (the dump's `decided` column)."""
    report(rows, lambda r: r['decided'], label)


def separations(rows, label):
    """Median [IQR] of each feature per placement and walker (recorded mounts)."""
    print(f'  {label}: median [p25, p75]')
    groups = {}
    for r in rows:
        if r['mount'] == 0:
            groups.setdefault((r['placement'], r['walker']), []).append(r['x'])
    for (p, w), g in sorted(groups.items()):
        cells = []
        for k in FEATURES + ['upz']:
            v = sorted(x[k] for x in g)
            n = len(v)
            cells.append(f'{k} {v[n // 2]:5.2f} [{v[n // 4]:5.2f},{v[3 * n // 4]:5.2f}]')
        print(f'    {p:6s} {w[:10]:10s} n={len(g):5d}  ' + '  '.join(cells))


def show(th, _unused=None):
    print(f"    limb: ln(rotation rate across gravity / (rad/s)) > {th['limb']:.3f}"
          f" ({math.exp(th['limb']):.3f} rad/s)")
    print(f"    swing: ln(horizontal / vertical acceleration RMS) + 0.5 ln(1 - |mean up|)"
          f" > {th['swing']:.3f}")
    print(f"    limb: ln(chord between up at successive heel strikes) > {th['limb_chord']:.3f}"
          f" ({math.exp(th['limb_chord']):.4f})")
    amp = math.degrees(2.0 * math.sqrt(math.exp(th['limb_wander'])))
    print(f"    limb without a gyroscope: ln(1 - |mean up|) > {th['limb_wander']:.3f}"
          f" (swing amplitude {amp:.1f} deg)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--build', default='build')
    ap.add_argument('--corpus', default='../shared/data/real')
    ap.add_argument('--population', help='a `simulate --population` directory (scored only)')
    ap.add_argument('--out', default='placement-features', help='where the feature CSVs go')
    a = ap.parse_args()
    tool = os.path.join(a.build, 'walkcompass_placement_features')
    os.makedirs(a.out, exist_ok=True)
    sets = {'inria': (sorted(glob.glob(os.path.join(a.corpus, 'inria-attitude', '*', ''))), 4)}
    if a.population:
        sets['population'] = (sorted(glob.glob(os.path.join(a.population, '*', ''))), 2)
    data = {}
    for name, (dirs, n) in sets.items():
        out = os.path.join(a.out, name + '.csv')
        subprocess.run([tool, '--remount', str(n), '--remount-seed', '1', '--frame-free', '-o',
                        out] + dirs, check=True)
        data[name] = load(out)
    inria = data['inria']
    walkers = sorted({r['walker'] for r in inria})
    print('# Per-feature separations')
    separations(inria, 'Inria')
    if 'population' in data:
        for r in data['population']:
            r['walker'] = 'population'
        separations(data['population'], 'population')
    print('\n# The frame-free classifier as built (the estimator\'s decisions)')
    baseline(inria, 'Inria')
    if 'population' in data:
        baseline(data['population'], 'population')
    print('\n# Leave one walker out')
    for w in walkers:
        cent, spread = fit([r for r in inria if r['walker'] == w])
        print(f'  fitted on {w}:')
        show(cent, spread)
        for v in walkers:
            if v != w:
                score([r for r in inria if r['walker'] == v], cent, spread, f'scored on {v}')
        if 'population' in data:
            score(data['population'], cent, spread, 'scored on the population')
    print('\n# Fitted on both walkers (the compiled-in thresholds)')
    cent, spread = fit(inria)
    show(cent, spread)
    for v in walkers:
        score([r for r in inria if r['walker'] == v], cent, spread, f'scored on {v} (fitted)')
    if 'population' in data:
        score(data['population'], cent, spread, 'scored on the population')


if __name__ == '__main__':
    sys.exit(main())
