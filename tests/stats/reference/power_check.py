#!/usr/bin/python3
"""Independent check of the t-test power of stats/src/power.cpp (Python standard library only).

The power P(T' > t(1 - alpha/2, df)), T' = (Z + ncp) / sqrt(V / df) noncentral t with
df = 2 (n - 1) and ncp = d sqrt(n / 2), is integrated as the mean over V ~ chi2(df) of
P(Z > t sqrt(V / df) - ncp) by Simpson's rule, and the t quantile is found by bisection on the
same integral at ncp = 0. About 1e-6 accurate for df = 4, better for larger df.

    python3 tests/stats/reference/power_check.py N,D,ALPHA ...

For example 20,1,0.05 gives 0.8689528 (R's power.t.test(n = 20, delta = 1)).
"""
import math, sys
from statistics import NormalDist
Phi = NormalDist().cdf
def chi2_pdf(v, k):
    if v <= 0: return 0.0
    return math.exp((k/2-1)*math.log(v) - v/2 - (k/2)*math.log(2) - math.lgamma(k/2))
def sf(t, df, ncp, N=20000):
    hi = df + 60*math.sqrt(2*df) + 60
    h = hi/N; s = 0.0
    for i in range(N+1):
        v = i*h; w = 1 if i in (0, N) else (4 if i % 2 else 2)
        s += w * chi2_pdf(v, df) * (1 - Phi(t*math.sqrt(v/df) - ncp))
    return s*h/3
def tq(p, df):
    lo, hi = 0.0, 100.0
    for _ in range(60):
        m = (lo+hi)/2
        if 1 - sf(m, df, 0.0, 20000) < p: lo = m
        else: hi = m
    return (lo+hi)/2
def power(n, d, alpha):
    df = 2*(n-1); return sf(tq(1-alpha/2, df), df, d*math.sqrt(n/2))
for n, d, a in [(float(x) for x in arg.split(',')) for arg in sys.argv[1:]]:
    print(n, d, a, power(n, d, a))
