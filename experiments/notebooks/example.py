"""Plan the MAGICC Lab mission, plot phi_i and the map, fly it at 2 speeds x 2 latencies. Usage: example.py OUT.png"""
import sys, pathlib  # noqa: E401
import matplotlib; matplotlib.use("Agg")  # noqa: E702 (writes files, needs no display)
import matplotlib.pyplot as plt, numpy as np, pandas as pd  # noqa: E401
import cti

s = cti.load_scenario(pathlib.Path(__file__).parents[1] / "scenarios" / "magicc_lab.yaml")
plan = cti.plan(s)
fig, (ax_phi, ax_map, ax_sweep) = plt.subplots(1, 3, figsize=(17, 5.5), layout="constrained")
theta = np.linspace(0.9 * plan.tot, 1.5 * plan.tot, 2000)  # s; phi is inf where a vehicle cannot make it
for phi in plan.coordination:
    ax_phi.plot(theta, phi(theta), label=f"$\\phi_{phi.vehicle_id}$")
ax_phi.plot(theta, plan.team_cost_at(theta), "k", label="sum")
ax_phi.axvline(plan.tot, color="k", ls=":", label=f"θ* = {plan.tot:.1f} s")
ax_phi.set(xlabel="time over target θ [s]", ylabel="cost", title="coordination functions")
ax_map.plot(*plan.graph_edges.T, color="0.85", lw=0.8)  # (m, 2, 2) edges -> m lines
for t in s.threats:
    ax_map.add_patch(plt.Circle(t.position, t.lethal_radius, color="tab:orange" if t.popup else "tab:red", alpha=0.6))
for v in plan.vehicles:  # sample(): columns t, x, y, heading, turn_rate, s
    ax_map.plot(*v.sample()[:, 1:3].T, label=f"vehicle {v.id}, {v.speed * 1000:.2f} mm/s")
ax_map.set(aspect="equal", xlim=s.field[0::2], ylim=s.field[1::2], xlabel="x [m]", ylabel="y [m]",
           title="plan (red: known threats, orange: pop-ups)")
rows = [dict(speed=f"x{k}", latency=str(lat), spread_s=r.tot_spread, hits=r.total_hits)
        for k in (1, 3) for lat in ("none", 7.5) for r in [cti.simulate(s, speed_scale=k, latency=lat)]]
table = pd.DataFrame(rows).pivot(index="latency", columns="speed", values="spread_s").loc[["none", "7.5"]]
table.plot.bar(ax=ax_sweep, logy=True, rot=0, xlabel="latency [s]", ylabel="TOT spread [s]", title="closed loop")
[ax.legend(fontsize="small") for ax in (ax_phi, ax_map)]
fig.savefig(sys.argv[1], dpi=110)
print(pd.DataFrame(rows).to_string(index=False))
