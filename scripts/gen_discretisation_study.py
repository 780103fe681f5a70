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
# discretisations (docs/model.md §1.4, §1.4b) on Panel A (1600, 1100, L = 15, exact prior and
# start) and Panel B (6400, 160, L = 40, xh2(0) = 2, prior (0.01, 0.01)), in both settings:
#   euler   - plant and observer one explicit Euler step each (the paper's semantics, (M30));
#   sampled - the plant integrated accurately under the held input, the observer a discrete
#             map between samples (the physical setting). The plant's integrator is dopri5
#             (rtol 1e-8, atol 1e-10): it agrees with cvode-bdf to ~1e-5 relative in every
#             metric at 1 ms and costs a tenth; the sampled ladder stops at 2.5e-4 to bound the
#             cost of reproduce (a sampled run costs ~1/h, the 6.25e-5 run ~0.8 s).
# Every run comes twice: over [0, 60] (ISE, ITAE, ISC, u_tv) and, id suffix _w, over [10, 60]
# for eo_sup and e2_sup (the transient of xh2(0) = 2 would otherwise be the sup); under
# sampled only at the two ends of the ladder, which is all the observed power needs.
# The h -> 0 reference is the sign STA under cvode-bdf (rtol 1e-10, atol 1e-12): the Filippov
# solution that all three discretisations approach (the b.l. width nu h and the implicit
# residual both vanish with h).
# Round-off: the STA runs under euler get the default ensemble at 1 ms only (roundoff = false
# below that and on the window runs), to keep reproduce's cost bounded; the
# sampled runs do not, except the implicit STA at 1 ms (roundoff = true: the initial-value kicks
# only, since the other arithmetic realisations are Euler's; cheap, because the implicit
# observer is a discrete map and the plant alone is integrated).
# Observed powers: slope of log sup against log h between the coarsest and the finest h. None
# for a sup that is exactly 0 at every h: the implicit STA (inside the band of (M18) it
# stores eo = 0 exactly) and Panel A's sign and b.l. runs under euler (exact start: the exact
# invariant eo = 0 of §1.4; the 1 ms ensembles show the generic value).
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
                for win in ("","_w"):
                    if win and sv=="sampled" and hk=="05": continue
                    rid=f"{pn}_{sk}_{sv}_{hk}{win}"
                    w("[[run]]")
                    w(f'id = "{rid}"')
                    lab=f"{pn}. {sl}, {sv}, h = {h:g}" + (", [10, 60]" if win else "")
                    w(f'label = "{lab}"')
                    w(f'scheme = "{sch}"\nkp = {p["kp"]}\nkv = {p["kv"]}\nL = {p["L"]}')
                    if p["extra"]: w(p["extra"].rstrip())
                    w(f"dt = {h:g}")
                    if win: w("from = 10")
                    w(f'solver = "{sv}"')
                    if sv=="sampled": w('plant_solver = "dopri5"')
                    if sv=="euler" and (win or h<9e-4): w("roundoff = false")
                    if sv=="sampled" and sk=="imp" and hk=="1ms" and not win: w("roundoff = true")
                    w("")
    for win in ("","_w"):
        w("[[run]]")
        w(f'id = "{pn}_ref{win}"')
        w(f'label = "{pn}. STA + sign, cvode-bdf (h -> 0)' + (', [10, 60]"' if win else '"'))
        w(f'scheme = "sta-sign"\nkp = {p["kp"]}\nkv = {p["kv"]}\nL = {p["L"]}')
        if p["extra"]: w(p["extra"].rstrip())
        if win: w("from = 10")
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
                w(f'label = "{pn}. {sl}, {sv}: observed power of h in {m} (h = {c[1]:g} .. {f[1]:g})"')
                w(f'expr = "log([{S}/{pn}_{sk}_{sv}_{c[0]}_w.{m}] / [{S}/{pn}_{sk}_{sv}_{f[0]}_w.{m}]) / log({ratio:g})"\n')
            for hk,h in (ladder[0],ladder[-1]):
                for m in ("ise","itae","isc"):
                    w("[[derived]]")
                    w(f'id = "{pn}_{sk}_{sv}_{hk}_d{m}"')
                    w(f'label = "{pn}. {sl}, {sv}, h = {h:g}: {m.upper()} relative to the h -> 0 reference"')
                    w(f'expr = "[{S}/{pn}_{sk}_{sv}_{hk}.{m}] / [{S}/{pn}_ref.{m}] - 1"\n')
open("data/studies/discretisation.toml","w").write("\n".join(out))
