#!/usr/bin/python3
"""Seed means and mean changes of the SEAN methods vs their baselines from a sweep runs.csv.

Usage: /usr/bin/python3 -B results/twins-full-head/aggregate.py results/twins-full-head/runs.csv
"""
import csv,collections,statistics as st,sys
rows=list(csv.DictReader(open(sys.argv[1])))
d=collections.defaultdict(list); re_=collections.defaultdict(int)
for r in rows:
    if r['status']!='ok': continue
    d[(r['sequence'],r['method'])].append((float(r['ape_rms_cm']),float(r['ttr_pct']),float(r['mtr_pct'])))
    re_[r['sequence']]+=int(r['reinits'])
seqs=sorted(set(k[0] for k in d))
def m(x,i): return st.mean(v[i] for v in x)
def sd(x,i): return st.stdev([v[i] for v in x]) if len(x)>1 else 0.0
for pair in (('ts-the-sean','esvo'),('aa-the-sean','esvo2')):
  for subset in ('all','no04a'):
    ch=[[],[],[]]; worse=[]
    for s in seqs:
        if subset=='no04a' and s.endswith('04a'): continue
        a=d[(s,pair[0])]; b=d[(s,pair[1])]
        for i in range(3): ch[i].append(100*(m(a,i)-m(b,i))/m(b,i))
        if ch[0][-1]>10: worse.append('%s %+.0f%%'%(s,ch[0][-1]))
    print(pair,subset,len(ch[0]),'APE %+.1f TTR %+.1f MTR %+.1f'%tuple(st.mean(c) for c in ch),'worse:',worse)
print()
for s in seqs:
    cells=[]
    for meth in ('esvo','ts-the-sean','esvo2','aa-the-sean'):
        x=d[(s,meth)]
        cells.append('%.1f±%.1f / %.1f / %.1f'%(m(x,0),sd(x,0),m(x,1),m(x,2)))
    print('| %s | %s | %d |'%(s,' | '.join(cells),re_[s]), len(d[(s,'esvo')]))
