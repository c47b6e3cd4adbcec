import subprocess,sys,statistics,os,re
bins=sys.argv[1].split(','); pairs=int(sys.argv[2]); n=sys.argv[3]; reps=sys.argv[4]
res={b:[] for b in bins}
for i in range(pairs):
    for b in bins:
        out=subprocess.run([b,'--n',n,'--kind','mono','--reps',reps],capture_output=True,text=True).stdout
        for l in out.splitlines():
            f=l.split()
            if len(f)>6 and f[0]==n and f[1]=='mono':
                res[b].append((float(f[2]),float(f[3]),float(f[5]),float(f[6]))); break
        print(os.path.basename(b), res[b][-1], round(os.getloadavg()[0],2), flush=True)
for b in bins:
    print(b,'median coll/s %.0f ev/s %.0f cpu coll/s %.0f cpu ev/s %.0f'%tuple(statistics.median(x[k] for x in res[b]) for k in range(4)))
a,c=bins
print('pair ratios cpu ev/s', [round(y[3]/x[3],3) for x,y in zip(res[a],res[c])])
