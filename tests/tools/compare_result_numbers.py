#!/usr/bin/env python3
# Before/after of the typed-results restructuring (docs/architecture.md): every number of the
# packing snapshot and of every wall run (snapshots, displacements, series) of two quick-default
# output folders, old schema 1 (commit f1785dd) against schema 2 (replica 0), compared exactly.
# Usage: compare_result_numbers.py OLD/silodem-out NEW/silodem-out
import json,glob,sys,math
def numbers(x, prefix=''):
    out={}
    if isinstance(x, dict):
        if set(x.keys())>={'value','unit'}: 
            out[prefix]=x['value']; return out
        for k,v in x.items(): out.update(numbers(v, prefix+'.'+k))
    elif isinstance(x, list):
        for i,v in enumerate(x): out.update(numbers(v, f'{prefix}[{i}]'))
    elif isinstance(x,(int,float)) and not isinstance(x,bool): out[prefix]=x
    return out
tot=same=0; diffs=[]; onlyold=[]
for study in ['upward-sweep','downward-sweep']:
    o=json.load(open(glob.glob(f'{sys.argv[1]}/{study}-*/result.json')[0]))
    n=json.load(open(glob.glob(f'{sys.argv[2]}/{study}-*/result.json')[0]))
    pairs=[('packing', o['packing']['snapshot'] if 'snapshot' in o['packing'] else o['packing'], n['packings'][0]['snapshot'])]
    for i,r in enumerate(o['runs']):
        nr=[x for x in n['runs'] if x['tag']==r['tag']][0]
        for key in ['snapshots','displacements','series','move_distance','relax_time']:
            pairs.append((f'{r["tag"]}.{key}', r[key], nr[key]))
    for name,a,b in pairs:
        na,nb=numbers(a),numbers(b)
        for k,v in na.items():
            if k not in nb: onlyold.append(name+k); continue
            tot+=1
            w=nb[k]
            if v==w or (isinstance(v,float) and isinstance(w,float) and math.isnan(v) and math.isnan(w)): same+=1
            else: diffs.append((study,name+k,v,w))
print(f'{tot} numbers compared, {same} identical, {len(diffs)} differ, {len(onlyold)} only in the old schema')
for d in diffs[:20]: print('DIFF',d)
for k in onlyold[:10]: print('OLD ONLY',k)
