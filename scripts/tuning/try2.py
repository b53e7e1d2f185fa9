import sys, dataclasses, json
from eventwalk.config import RunConfig, GaitConfig, ControlConfig
from eventwalk.sim.terrain import flat
from eventwalk.experiments.walk import run_walk
from eventwalk.experiments.plots import plot_walk
import numpy as np
args = dict(a.split('=') for a in sys.argv[1:])
gait = dataclasses.replace(GaitConfig(), **{k[2:]: type(getattr(GaitConfig(), k[2:]))(v) for k, v in args.items() if k.startswith('g.')})
ctrl = dataclasses.replace(ControlConfig(), **{k[2:]: float(v) for k, v in args.items() if k.startswith('c.')})
from eventwalk.robot.params import RobotParams, ServoParams
rp = RobotParams()
kpm = float(args.get('kpm', 1)); kvm = float(args.get('kvm', 1))
rob = {}
for nm in ('servo_hip','servo_knee','servo_ankle','servo_pelvis'):
    sv = getattr(rp, nm); rob[nm] = dataclasses.replace(sv, kp=sv.kp*kpm, kv=sv.kv*kvm)
rob.update({k[2:]: float(v) for k, v in args.items() if k.startswith('r.')})
rp = dataclasses.replace(rp, **rob)
cfg = RunConfig(robot=rp, gait=gait, control=ctrl, mode=args.get('mode','normal'))
r, log = run_walk(cfg, flat())
d = r.to_dict(); ev = d.pop('events')
print(json.dumps({k: (round(v,4) if isinstance(v,float) else v) for k,v in d.items()}))
print([ (e['kind'], round(e['t_s'],3)) for e in ev][:8])
jl = log.column('joint_limit'); 
if jl.any(): print('first joint limit at t=', log.column('t')[np.argmax(jl>0)], 'phase', log.phases[np.argmax(jl>0)])
plot_walk(log, r, args.get('out','/tmp/walk.png'))
if 'zoom' in args:
    import matplotlib; matplotlib.use('Agg'); import matplotlib.pyplot as plt
    t0, t1 = map(float, args['zoom'].split(','))
    t = log.column('t'); sel = (t>=t0)&(t<=t1)
    fig, ax = plt.subplots(3,1, figsize=(12,9), sharex=True)
    for a, c in zip(ax[:2], 'xy'):
        a.plot(t[sel], log.column('zmp_'+c)[sel], label='zmp'); a.plot(t[sel], log.column('zmp_ref_'+c)[sel], label='ref')
        a.plot(t[sel], log.column('true_com_'+c)[sel], label='true com'); a.plot(t[sel], log.column('cog_ref_'+c)[sel], label='cog ref'); a.legend(); a.grid()
    ax[2].plot(t[sel], log.column('left_fz')[sel]); ax[2].plot(t[sel], log.column('right_fz')[sel]); ax[2].grid()
    fig.savefig('/tmp/zoom.png', dpi=80)
import math
from eventwalk.robot.params import JOINT_NAMES
# joint extremes are on the controller; re-run quickly not possible here
if 'dump' in args:
    t0, t1 = map(float, args['dump'].split(','))
    t = log.column('t'); sel = (t>=t0)&(t<=t1)
    cols = ['t','zmp_ref_y','zmp_y','cog_ref_y','cog_y','true_com_y','left_fz','right_fz','roll_deg','foot_left_z','foot_right_z']
    print(' '.join(f'{c:>11s}' for c in cols))
    for i in np.flatnonzero(sel)[::10]:
        print(' '.join(f'{log.column(c)[i]:11.4f}' for c in cols))
ph = np.array(log.phases); t = log.column('t')
ex = log.column('zmp_x') - log.column('zmp_ref_x'); ey = log.column('zmp_y') - log.column('zmp_ref_y')
for name in ('DSP','SSP'):
    sel = (ph == name) & np.isfinite(ex) & (t > 1.0) & (t < t[-1]-2.0)
    print(name, 'rms x %.4f y %.4f  mean x %.4f y %.4f' % (np.sqrt(np.mean(ex[sel]**2)), np.sqrt(np.mean(ey[sel]**2)), np.mean(ex[sel]), np.mean(ey[sel])))
sel = np.isfinite(ex) & (t > 1.0) & (t < t[-1]-2.0)
print('walk rms x %.4f y %.4f' % (np.sqrt(np.mean(ex[sel]**2)), np.sqrt(np.mean(ey[sel]**2))))
