"""Realisation orders of every shared WAMIT file: the per-pair fit against the shared-pole one.

``python benches/realisation_orders.py`` (needs ``../shared/data/real``) prints, for each
``*.1`` file, the number of states of ``fost.fit_state_space(hd, method=...)`` with the file's own
B(w) and default tolerances, and for the shared fit its errors, passivity and how its poles were
found (ERA or vector fitting). Not a timed bench: an inventory for docs/performance.md.
"""

from __future__ import annotations

import time
from pathlib import Path

import fost

ROOT = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "real"
RHO = {"wecsim": 1000.0}


def main() -> None:
    files = sorted(ROOT.rglob("*.1"))
    print("| kernel | per pair | shared | how | fit time |")
    print("| --- | --- | --- | --- | --- |")
    for f in files:
        rel = f.relative_to(ROOT)
        rho = RHO.get(rel.parts[0], 1025.0)
        try:
            hd = fost.read_wamit(f, rho=rho)
        except fost.FostError as e:
            print(f"| {rel} | unreadable: {e} | | | |")
            continue
        pp = fost.fit_state_space(hd, method="per_pair")
        t0 = time.perf_counter()
        sh = fost.fit_state_space(hd, method="shared")
        took = time.perf_counter() - t0
        err = f"K {sh.stat('k_error'):.1e}, B {sh.stat('b_error'):.1e}"
        ok = "converged" if sh.converged else "NOT converged"
        ok += ", passive" if sh.passive else ", not passive"
        row = f"| {rel} | {pp.order} | {sh.order} ({err}; {ok}) | {sh.pole_method} | {took:.1f} s |"
        print(row, flush=True)


if __name__ == "__main__":
    main()
