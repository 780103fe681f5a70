# Writes data/studies/discretisation.toml (the step-size study of the three STA discretisations):
# the file is long and regular, so it is generated; edit here and rerun from the repository root,
# python3 scripts/gen_discretisation_study.py.
import math
H=[("1ms",1e-3),("05",5e-4),("025",2.5e-4),("0125",1.25e-4),("0625",6.25e-5)]
SCH=[("sign","sta-sign","STA + sign"),("bl","sta-bl","STA + b.l."),("imp","sta-implicit","implicit STA")]
PAN={"A":dict(kp=1600,kv=1100,L=15,extra=""),"B":dict(kp=6400,kv=160,L=40,extra="xh2_0 = 2\nprior = [0.01, 0.01]\n")}
SOLV=[("euler",H),("sampled",H[:3])]
out=[]
w=out.append
w('''# What a proper discretisation changes: the step-size sensitivity of the three STA
# discretisations (docs/model.md §1.4, §1.5) on Panel A (1600, 1100, L = 15, exact prior and
# start) and Panel B (6400, 160, L = 40, xh2(0) = 2, prior (0.01, 0.01)), in both settings:
#   euler   - plant and observer one explicit Euler step each (the paper's semantics, (M30));
#   sampled - the plant integrated accurately under the held input, the observer a discrete
#             map between samples (the physical setting). The plant's integrator is dopri5
#             (rtol 1e-8, atol 1e-10): it agrees with cvode-bdf to ~1e-5 relative in every
#             metric at 1 ms and costs a tenth; the sampled ladder stops at 2.5e-4 to bound the
#             cost of reproduce (a sampled run costs ~1/h, the 6.25e-5 run ~0.8 s).
# Every run takes ISE, ITAE, ISC and u_tv over [0, 60] and eo_sup, e2_sup over [10, 60]
# (sup_from = 10: the transient of xh2(0) = 2 would otherwise be the sup); under sampled the
# ladder keeps the 0.5 ms rung only for the implicit STA, the cheap one (a sampled run costs
# ~1/h).
# The h -> 0 reference is the sign STA under cvode-bdf (rtol 1e-10, atol 1e-12): the Filippov
# solution that all three discretisations approach (the b.l. width nu h and the implicit
# residual both vanish with h).
# Round-off: the sign and implicit STA runs under euler get the default ensemble at 1 ms only
# (the b.l. runs' ensembles are Tables 3, 5 and 6's); roundoff = false below 1 ms and on the
# window runs, to keep reproduce's cost bounded. The sampled runs get none, except the implicit
# STA at 1 ms (roundoff = true: the initial-value kicks only, since the other arithmetic
# realisations are Euler's; cheap, because the implicit observer is a discrete map).
# Observed powers: slope of log sup against log h between the coarsest and the finest h. None
# for a sup that is exactly 0 at every h: the implicit STA (inside the band of (M18) it
# stores eo = 0 exactly) and Panel A's sign and b.l. runs under euler (exact start: the exact
# invariant eo = 0 of §1.4; the 1 ms sign ensemble shows the generic value).
# Matrices: one table per panel of every run's ISE, ITAE and ISC relative to the panel's
# reference, rows (scheme, solver), columns h; the derived rows *_d* are the same ratios at the
# ends of each ladder.
# The claims about these results are ours, not the paper's (data/claims.toml, "obsverify:").
[study]
id = "discretisation"
order = 95
where = "obsverify: discretisation study"
title = "What a proper discretisation changes"
description = "Step-size sensitivity of sta-sign, sta-bl and sta-implicit, all-Euler and sampled-data"

[defaults]
T = 60
''')
for pn,p in PAN.items():
    for sv,ladder in SOLV:
        for sk,sch,sl in SCH:
            for hk,h in ladder:
                for win in ("",):
                    if sv=="sampled" and hk=="05" and (win or sk!="imp"): continue
                    rid=f"{pn}_{sk}_{sv}_{hk}{win}"
                    w("[[run]]")
                    w(f'id = "{rid}"')
                    lab=f"{pn}. {sl}, {sv}, h = {h:g}" + (", [10, 60]" if win else "")
                    w(f'label = "{lab}"')
                    w(f'scheme = "{sch}"\nkp = {p["kp"]}\nkv = {p["kv"]}\nL = {p["L"]}')
                    if p["extra"]: w(p["extra"].rstrip())
                    w(f"dt = {h:g}")
                    w("sup_from = 10")
                    w(f'solver = "{sv}"')
                    if sv=="sampled": w('plant_solver = "dopri5"')
                    if sv=="euler" and (win or h<9e-4 or sk=="bl"): w("roundoff = false")
                    if sv=="sampled" and sk=="imp" and hk=="1ms" and not win: w("roundoff = true")
                    w("")
    for win in ("",):
        w("[[run]]")
        w(f'id = "{pn}_ref{win}"')
        w(f'label = "{pn}. STA + sign, cvode-bdf (h -> 0)' + (', [10, 60]"' if win else '"'))
        w(f'scheme = "sta-sign"\nkp = {p["kp"]}\nkv = {p["kv"]}\nL = {p["L"]}')
        if p["extra"]: w(p["extra"].rstrip())
        w("sup_from = 10")
        w('solver = "cvode-bdf"\nrtol = 1e-10\natol = 1e-12\n')
S="discretisation"
for pn in PAN:
    for sv,ladder in SOLV:
        for sk,sch,sl in SCH:
            c,f=ladder[0],ladder[-1]
            ratio=c[1]/f[1]
            for m in ("eo_sup","e2_sup"):
                if (m=="eo_sup" and sk=="imp") or (pn=="A" and sv=="euler" and sk!="imp"): continue
                w("[[derived]]")
                w(f'id = "{pn}_{sk}_{sv}_p_{m}"')
                what = "log-slope of" if sk=="imp" else "observed power of h in"
                w(f'label = "{pn}. {sl}, {sv}: {what} {m} (h = {c[1]:g} .. {f[1]:g})"')
                if sk=="imp": w('note = "not a power law: the finer steps sit in the band of (M18), where e2_sup is round-off and plant-solver error (~1e-11)"')
                w(f'expr = "log([{S}/{pn}_{sk}_{sv}_{c[0]}.{m}] / [{S}/{pn}_{sk}_{sv}_{f[0]}.{m}]) / log({ratio:g})"\n')
            for hk,h in (ladder[0],ladder[-1]):
                for m in ("ise","itae","isc"):
                    w("[[derived]]")
                    w(f'id = "{pn}_{sk}_{sv}_{hk}_d{m}"')
                    w(f'label = "{pn}. {sl}, {sv}, h = {h:g}: {m.upper()} relative to the h -> 0 reference"')
                    w(f'expr = "[{S}/{pn}_{sk}_{sv}_{hk}.{m}] / [{S}/{pn}_ref.{m}] - 1"\n')
DESC=("Each STA discretisation over h = 1 ms .. 62.5 us (sampled-data: .. 0.25 ms), against the sign "
"STA under cvode-bdf, the h -> 0 limit (dashed). Two settings, both shown, neither preferred. "
"All-Euler (solver euler, the paper's semantics, (M30)): plant and observer take one explicit "
"Euler step each. The implicit observer's position update uses its new velocity xh2+, the Euler "
"plant's the old x2, so on the invariant it lags the plant by one step: the residual is "
"w = h^2 f, and where |f| exceeds kis the step leaves the band |w| <= h^2 kis of (M18) and "
"chatters (Panel A at 1 ms and 0.5 ms, kis = 16.5). Sampled-data (solver sampled, the physical "
"setting): the plant is integrated accurately under the held input and the observer is a "
"discrete map between samples, as on a rig; the implicit residual is then about h^2 f/2, an "
"ordinary first-order error, and the implicit STA stays on eo = 0. For the explicit sign STA, "
"Levant's homogeneity result predicts eo = O(h^2) and e2 = O(h); the observed powers (derived "
"rows *_p_eo_sup, *_p_e2_sup) measure it. The b.l. STA's layer width nu h shrinks with h, so "
"its figures converge to the limit as well, but slowly. Round-off: the 1 ms all-Euler runs "
"carry the default ensemble (Round-off section); the implicit Panel B figure at 1 ms under "
"all-Euler is one mode of a multimodal ensemble, its sampled-data figures are robust.")
PLOTS=[("isc","ISC","ISC against h"),("itae","ITAE","ITAE against h"),("u_tv","u_tv (1/s)","u_tv: total variation of u per second"),
       ("eo_sup","eo_sup over [10, 60] (rad)","eo_sup over [10, 60] against h"),("e2_sup","e2_sup over [10, 60] (rad/s)","e2_sup over [10, 60] against h")]
first=True
for pn in PAN:
    for m,yl,title in PLOTS:
        win=""
        series=[];labels=[]
        for sv,ladder in SOLV:
            for sk,sch,sl in SCH:
                ids=[f"{pn}_{sk}_{sv}_{hk}{win}" for hk,h in ladder if not (sv=="sampled" and hk=="05" and (win or sk!="imp"))]
                series.append("["+", ".join(f'"{i}"' for i in ids)+"]"); labels.append(f'"{sl}, {sv}"')
        w("[[sweep_plot]]")
        w(f'id = "disc_{pn}_{m}"')
        w('x = "dt"'); w(f'y = "{m}"')
        w("series = [\n  "+",\n  ".join(series)+"]")
        w("labels = ["+", ".join(labels)+"]")
        w(f'reference = "{pn}_ref{win}"')
        if first:
            w('section = "What a proper discretisation changes"')
            w(f'description = "{DESC}"')
            first=False
        w(f'title = "Panel {pn}: {title}"')
        w('xlabel = "h (s)"')
        w(f'ylabel = "{yl}"')
        cap="Panel A: (1600, 1100), L = 15, exact prior and start." if pn=="A" else "Panel B: (6400, 160), L = 40, xh2(0) = 2, prior (0.01, 0.01)."
        w(f'caption = "{cap} Dashed: the sign STA under cvode-bdf (rtol 1e-10), h -> 0."\n')
# One matrix per panel: the relative errors of every run against the panel's h -> 0 reference.
for pn in PAN:
    ids=[f"{pn}_{sk}_{sv}_{hk}" for sv,ladder in SOLV for sk,sch,sl in SCH for hk,h in ladder
         if not (sv=="sampled" and hk=="05" and sk!="imp")]
    w("[[matrix]]")
    w(f'id = "discretisation_{pn}"')
    w(f'title = "Panel {pn}: ISE, ITAE and ISC relative to the h -> 0 reference (the sign STA under cvode-bdf)"')
    w(f'reference = "{pn}_ref"')
    w("runs = [\n  "+",\n  ".join(", ".join(f'"{i}"' for i in ids[k:k+4]) for k in range(0,len(ids),4))+"]")
    w('metrics = ["ise", "itae", "isc"]\n')
open("data/studies/discretisation.toml","w").write("\n".join(out))
