#!/usr/bin/env python3
"""Accuracy against cost of added-mass scaling on a cut slope (docs/engine.md, "Mass scaling";
docs/performance/engine/mass_scaling.png).

    bench/engine/mass_scaling_sweep.py TALUS CASE OUT [--jobs N] [--reuse] [--set KEY=VALUE ...]

CASE is a cut model whose keyblock stage flags blocks for a dynamic check and whose mechanics stage is a
dynamic run (cases/keyblock/slope_screen.toml). Runs, on one thread:
- the unscaled reference (`mechanics.mass_scaling="none"`) and the same with dt_safety 0.35 (the model's own
  sensitivity to its time step);
- `mass_scaling="added_mass"` for each limit below, and for the case's limit with geometry_update_distance 1e-4 m.
For each run it records the CPU seconds of the process, the steps, the step, the added mass, and the error of
the flagged blocks' displacements against the reference: the largest relative error of one block and that of
their volume-weighted mean displacement. Writes OUT/mass_scaling.csv and OUT/mass_scaling.png (gnuplot).
Runs that warn (added mass above 2 %: the failure the summary reports) are drawn apart. --jobs N runs N
cases at once (each on one thread; the CPU seconds are each process's own, from wait4); --reuse takes the
runs already in OUT (their CPU seconds from OUT/RUN/cpu_s.txt when there). The chart's cost axis is the step
count (deterministic: the same on any machine and under any load); the CSV also has the CPU seconds.
"""
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys

LIMITS = [1e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0, 3.0]

talus, case, out = sys.argv[1], sys.argv[2], sys.argv[3]
extra = sys.argv[4:]
jobs, reuse = 1, False
while extra[:1] in (['--jobs'], ['--reuse']):
    if extra[0] == '--jobs':
        jobs, extra = int(extra[1]), extra[2:]
    else:
        reuse, extra = True, extra[1:]
os.makedirs(out, exist_ok=True)
env = dict(os.environ, OMP_NUM_THREADS='1')


def run(name, sets):
    run_dir = os.path.join(out, name)
    cmd = [talus, 'run', case, '--quiet', '--threads', '1', '--out', run_dir,
           '--set', 'mechanics.max_steps=2000000'] + extra
    for s in sets:
        cmd += ['--set', s]
    summary, cpu_file = os.path.join(run_dir, 'summary.json'), os.path.join(run_dir, 'cpu_s.txt')
    if reuse and os.path.exists(summary):
        s = json.load(open(summary))
        s['cpu_s'] = float(open(cpu_file).read()) if os.path.exists(cpu_file) else math.nan
        return s
    p = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        sys.exit(f'{name}: talus exited with {p.returncode} ({" ".join(cmd)})')
    s = json.load(open(os.path.join(run_dir, 'summary.json')))
    s['cpu_s'] = usage.ru_utime + usage.ru_stime
    with open(cpu_file, 'w') as f:
        f.write(f"{s['cpu_s']}\n")
    return s


def flagged(s):
    return {b['id']: b for b in s['mechanics']['keyblock_flagged']}


def volumes(s):
    return {b['block']: b['volume'] for b in s['keyblock']['screen']['exposed']}


SCALED = ['mechanics.mass_scaling="added_mass"']
RUNS = [('reference', 'reference', 0.0, 0.0, ['mechanics.mass_scaling="none"']),
        ('dt035', 'dt_safety 0.35', 0.0, 0.0, ['mechanics.mass_scaling="none"', 'mechanics.dt_safety=0.35'])]
RUNS += [(f'limit_{x:g}', f'limit {x:g}', x, 0.0, SCALED + [f'mechanics.mass_scaling_limit={x:g}']) for x in LIMITS]
RUNS.append(('limit_0.01_d1e-4', 'limit 0.01, d 1e-4 m', 0.01, 1e-4,
             SCALED + ['mechanics.mass_scaling_limit=0.01', 'mechanics.geometry_update_distance=1e-4']))
with concurrent.futures.ThreadPoolExecutor(jobs) as pool:  # the longest (unscaled) runs start first
    summaries = list(pool.map(lambda r: run(r[0], r[4]), RUNS))
ref = summaries[0]
vol = volumes(ref)
ref_u = {i: math.dist(b['displacement'], [0, 0, 0]) for i, b in flagged(ref).items()}
ref_mean = sum(vol[i] * u for i, u in ref_u.items()) / sum(vol[i] for i in ref_u)


def row(label, limit, d, s):
    m = s['mechanics']
    u = {i: math.dist(b['displacement'], [0, 0, 0]) for i, b in flagged(s).items()}
    mean = sum(vol[i] * x for i, x in u.items()) / sum(vol[i] for i in u)
    ms = m.get('mass_scaling', {})
    return {'run': label, 'limit': limit, 'geometry_update_distance_m': d, 'cpu_s': s['cpu_s'], 'steps': m['steps'],
            'dt_s': m['dt'], 'added_fraction': ms.get('added_fraction', 0.0), 'largest_factor': ms.get('largest_factor', 1.0),
            'max_block_error': max(abs(u[i] / ref_u[i] - 1) for i in u),
            'mean_error': abs(mean / ref_mean - 1), 'warned': int(any('mass scaling added' in w for w in s.get('warnings', [])))}


rows = [row(r[1], r[2], r[3], s) for r, s in zip(RUNS, summaries)]
for r in rows:
    print(f"{r['run']:22s} cpu {r['cpu_s']:7.2f} s steps {r['steps']:7d} dt {r['dt_s']:.3e} added {r['added_fraction']:.2e} "
          f"factor {r['largest_factor']:8.1f} block error {r['max_block_error']:.2e} mean error {r['mean_error']:.2e}"
          f"{' (warned)' if r['warned'] else ''}")
with open(os.path.join(out, 'mass_scaling.csv'), 'w', newline='') as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
dat = os.path.join(out, 'mass_scaling.dat')
groups = [('unscaled (dt_safety 0.35)', lambda r: r['run'] == 'dt_safety 0.35'),
          ('added mass, limit labelled', lambda r: r['limit'] > 0 and r['geometry_update_distance_m'] == 0 and not r['warned']),
          ('added mass above 2 % (warned)', lambda r: r['limit'] > 0 and r['warned']),
          ('limit 0.01 and geometry_update_distance 1e-4 m', lambda r: r['geometry_update_distance_m'] > 0)]
with open(dat, 'w') as f:
    for name, keep in groups:
        f.write(f'# {name}\n')
        block = [r for r in rows if keep(r)]
        for r in block:
            f.write(f"{r['steps']} {max(r['max_block_error'], 1e-4)} {max(r['mean_error'], 1e-4)} {r['limit']:g}\n")
        if not block:
            f.write('NaN NaN NaN -\n')
        f.write('\n\n')
gp = os.path.join(out, 'mass_scaling.gp')
with open(gp, 'w') as f:
    f.write(f"""set terminal pngcairo size 1000,650 noenhanced
set output '{os.path.join(out, 'mass_scaling.png')}'
set title 'Added-mass scaling: flagged blocks after the dynamic run against cost ({os.path.basename(case)})'
set xlabel 'steps of the 0.5 s run (unscaled reference: {ref["mechanics"]["steps"]} steps)'
set ylabel 'relative error against the unscaled run (0 drawn at 1e-4)'
set logscale xy
set key inside right top font ',9'
plot '{dat}' index 0 using 1:2 with points pt 6 ps 1.6 lc rgb '#555555' title 'unscaled, dt_safety 0.35: largest block error', \\
     '{dat}' index 1 using 1:2 with linespoints pt 7 lc rgb '#009e73' title 'added mass: largest block error', \\
     '{dat}' index 1 using 1:3 with linespoints pt 5 lc rgb '#0072b2' title 'added mass: volume-weighted mean', \\
     '{dat}' index 1 using 1:2:4 with labels offset 0,1 font ',8' notitle, \\
     '{dat}' index 2 using 1:2 with points pt 9 ps 1.6 lc rgb '#d55e00' title 'added mass above 2 % (warned): largest block error', \\
     '{dat}' index 2 using 1:2:4 with labels offset 0,1 font ',8' textcolor rgb '#d55e00' notitle, \\
     '{dat}' index 3 using 1:2 with points pt 13 ps 1.6 lc rgb '#cc79a7' title 'limit 0.01 + geometry update distance 1e-4 m'
""")
subprocess.run(['gnuplot', gp], check=True)
print('wrote', os.path.join(out, 'mass_scaling.csv'), 'and', os.path.join(out, 'mass_scaling.png'))
