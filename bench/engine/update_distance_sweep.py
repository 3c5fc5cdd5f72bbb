#!/usr/bin/env python3
"""Accuracy against cost of the geometry update distance d on a case (docs/engine.md, "Limitation: masses
with rock bridges"; docs/performance/engine/update_distance.png).

    bench/engine/update_distance_sweep.py TALUS CASE OUT [--set KEY=VALUE ...]

Runs `TALUS run CASE --set mechanics.geometry_update_distance=D` for each D below (one thread), once with
the case as it is and once with its third joint set persistent (`joint_set[2].persistence=1`, no rock
bridges), and writes OUT/update_distance.csv (one row per run) and OUT/update_distance.png (gnuplot): the
relative difference of the final elastic energy from the d = 0 run of the same variant against the wall
time of the mechanics stage. Runs that did not converge are drawn apart.
"""
import csv
import json
import os
import subprocess
import sys

DISTANCES = [0.0, 1e-7, 3e-7, 1e-6, 3e-6, 1e-5, 3e-5, 1e-4, 1e-3]
VARIANTS = [('rock bridges (as the case)', []), ('persistent joints', ['--set', 'joint_set[2].persistence=1'])]

talus, case, out = sys.argv[1], sys.argv[2], sys.argv[3]
extra = sys.argv[4:]
os.makedirs(out, exist_ok=True)
env = dict(os.environ, OMP_NUM_THREADS='1')
rows = []
for name, variant in VARIANTS:
    reference = None
    for d in DISTANCES:
        run_dir = os.path.join(out, f"{'bridges' if not variant else 'persistent'}_d{d:g}")
        cmd = [talus, 'run', case, '--quiet', '--out', run_dir, '--set', f'mechanics.geometry_update_distance={d:g}',
               '--set', 'mechanics.max_steps=200000'] + variant + extra
        subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL)
        s = json.load(open(os.path.join(run_dir, 'summary.json')))
        m, e = s['mechanics'], s['mechanics']['energy']
        if d == 0.0:
            reference = e['elastic']
        rows.append({'variant': name, 'd_m': d, 'steps': m['steps'], 'converged': int(m['converged']),
                     'elastic_J': e['elastic'], 'elastic_error': abs(e['elastic'] - reference) / reference,
                     'contact_geometry_J': e['contact_geometry'], 'balance_error': e['balance_error'],
                     'mechanics_s': s['timing']['mechanics_s']})
        print(f"{name:28s} d {d:8.1e} steps {m['steps']:6d} converged {m['converged']!s:5s} "
              f"elastic {e['elastic']:9.2f} J error {rows[-1]['elastic_error']:.2e} time {rows[-1]['mechanics_s']:.2f} s")
with open(os.path.join(out, 'update_distance.csv'), 'w', newline='') as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
# gnuplot: one series per variant; not converged runs as separate points. Errors of 0 are drawn at 1e-6.
dat = os.path.join(out, 'update_distance.dat')
with open(dat, 'w') as f:
    for i, (name, _) in enumerate(VARIANTS):
        for conv in (1, 0):
            f.write(f'# {name}, converged {conv}\n')
            block = [r for r in rows if r['variant'] == name and r['converged'] == conv]
            for r in block:
                f.write(f"{r['mechanics_s']} {max(r['elastic_error'], 1e-6)} {r['d_m']:g}\n")
            if not block:  # gnuplot merges empty blocks, which would shift the indices below
                f.write('NaN NaN -\n')
            f.write('\n\n')
gp = os.path.join(out, 'update_distance.gp')
with open(gp, 'w') as f:
    f.write(f"""set terminal pngcairo size 900,600
set output '{os.path.join(out, 'update_distance.png')}'
set title 'Geometry update distance d: final elastic energy against cost ({os.path.basename(case)})'
set xlabel 'mechanics stage wall time [s] (1 thread)'
set ylabel '|E_el(d) - E_el(0)| / E_el(0) (0 drawn at 1e-6)'
set logscale xy
set format y '10^{{%L}}'
set key top right
plot '{dat}' index 0 using 1:2 with points pt 7 ps 1.5 title '{VARIANTS[0][0]}', \\
     '{dat}' index 0 using 1:2:3 with labels offset 0,1 font ',8' textcolor rgb '#9400d3' notitle, \\
     '{dat}' index 1 using 1:2 with points pt 6 ps 2.5 title '{VARIANTS[0][0]}: not converged (200,000 steps)', \\
     '{dat}' index 2 using 1:2 with points pt 5 ps 1.2 title '{VARIANTS[1][0]}', \\
     '{dat}' index 2 using 1:2:3 with labels offset 0,-1 font ',8' textcolor rgb '#e69f00' notitle, \\
     '{dat}' index 3 using 1:2 with points pt 4 ps 2.5 title '{VARIANTS[1][0]}: not converged (200,000 steps)'
""")
subprocess.run(['gnuplot', gp], check=True)
print('wrote', os.path.join(out, 'update_distance.csv'), 'and', os.path.join(out, 'update_distance.png'))
