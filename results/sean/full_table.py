import csv,subprocess,os
tw=['rpg_box','rpg_monitor','rpg_bin','rpg_desk','mvsec_indoor_flying1']
def rd(p):
    r=list(csv.DictReader(open(p)))[-1]; return float(r['ape_rms_cm']),float(r['ttr_pct']),float(r['mtr_pct']),int(r['reinits'])
def old(m,s):
    t=subprocess.run(['git','show',f'HEAD:results/twins-full/runs/{s}__{m}__s0/metrics.csv'],capture_output=True,text=True,cwd='/work/main').stdout
    r=list(csv.DictReader(t.splitlines()))[-1]; return float(r['ape_rms_cm']),float(r['ttr_pct']),float(r['mtr_pct']),int(r['reinits'])
print('| twin | method vs baseline | baseline APE / TTR / MTR | R20T6cf APE / TTR / MTR (reinits) | dAPE / dTTR / dMTR | previous presets dAPE / dTTR / dMTR |')
print('|---|---|---|---|---|---|')
summ={}
for ts,base in (('ts-the-sean','esvo'),('aa-the-sean','esvo2')):
    for s in tw:
        p=f'/work/main/results/sean/tune2/{ts}-R20T6cf-full__{s}__s0/metrics.csv'
        if not os.path.exists(p): continue
        b=old(base,s); n=rd(p); o=old(ts,s)
        d=[100*(n[i]/b[i]-1) for i in range(3)]; do=[100*(o[i]/b[i]-1) for i in range(3)]
        summ.setdefault(ts,[]).append((d,do,s))
        print('| %s | %s vs %s | %.2f / %.1f / %.1f | %.2f / %.1f / %.1f (%d) | %+.0f / %+.0f / %+.0f %% | %+.0f / %+.0f / %+.0f %% |'%(s,ts,base,*b[:3],*n,*d,*do))
print()
print('| method | twins | mean dAPE | mean dTTR | mean dMTR | previous presets (same twins) | worst twin dAPE |')
print('|---|---|---|---|---|---|---|')
for k,v in summ.items():
    for lab,sel in (('RPG',[x for x in v if x[2].startswith('rpg')]),('RPG + mvsec1',v)):
        m=[sum(x[0][i] for x in sel)/len(sel) for i in range(3)]; mo=[sum(x[1][i] for x in sel)/len(sel) for i in range(3)]
        print('| %s | %s (%d) | %+.0f %% | %+.0f %% | %+.0f %% | %+.0f / %+.0f / %+.0f %% | %+.0f %% |'%(k,lab,len(sel),*m,*mo,max(x[0][0] for x in sel)))
