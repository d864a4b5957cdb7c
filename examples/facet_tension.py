"""Where the first grain-boundary tension sits (exploratory, issue 19): each bonded smooth
joint's normal stress against the mean over its grain facet (the joints between the same two
grains), in UCS specimens stopped as the boundary cracking starts.

If round discs wedging a boundary open at the disc scale set the onset of cracking, the tension
would vary from joint to joint along a facet, and a facet's mean would sit far below its
joints' peaks. If the facets are loaded as wholes (grain-scale stress), the between-facet part
of the joints' stress variance is large and the facet means reach the joints' peaks.

    python examples/facet_tension.py --seeds 11 12 --stops 0.10 0.15 0.20

Each seed: the 25 x 50 mm `ldb-granite` specimen, loaded at the UCS defaults, stopped at the first
chunk whose axial stress exceeds each fraction of that seed's peak (the peak from a full run of
the same specimen; the engine is deterministic, so the stopped runs retrace it).
"""

from __future__ import annotations

import argparse

import numpy as np

import gbmpp
from gbmpp.protocols import ucs
from gbmpp.protocols.control import Control, Interrupted

BONDED = 3  # sj_state of a bonded smooth joint


def facet_table(spec: gbmpp.Specimen) -> dict[str, np.ndarray]:
    """Bonded joints: normal stress (Pa, tension +), sj_ten (Pa), facet index, facet mean (Pa,
    tension +, area-weighted), the facet's |n_y| (0: a boundary along the load)."""
    sim = spec.sim
    j = sim.joints()
    tags = np.asarray(sim.tags)
    row = np.empty(tags.max() + 1, dtype=np.int64)
    row[tags] = np.arange(len(tags))
    keep = j["state"] == BONDED
    ga = spec.particle_grain[row[j["tag_a"][keep]]]
    gb = spec.particle_grain[row[j["tag_b"][keep]]]
    pair = np.minimum(ga, gb) * (spec.n_grains + 1) + np.maximum(ga, gb)
    _, facet = np.unique(pair, return_inverse=True)
    area, fn = j["area"][keep], j["fn"][keep]
    mean = -np.bincount(facet, fn) / np.bincount(facet, area)
    ny = np.bincount(facet, np.abs(j["ny"][keep]) * area) / np.bincount(facet, area)
    return {
        "sigma": -fn / area,
        "ten": j["sj_ten"][keep],
        "facet": facet,
        "facet_mean": mean,
        "facet_ny": ny,
    }


def between_share(sigma: np.ndarray, facet: np.ndarray) -> float:
    """Share of the joints' stress variance that lies between facets (one-way ANOVA R²)."""
    counts = np.bincount(facet)
    means = np.bincount(facet, sigma) / counts
    total = np.sum((sigma - sigma.mean()) ** 2)
    return float(np.sum(counts * (means - sigma.mean()) ** 2) / total)


def load_until(spec: gbmpp.Specimen, stress: float) -> float:
    """Load `spec` at the UCS defaults until the first chunk whose axial stress exceeds `stress`
    (Pa); that chunk's stress."""

    class StopAt(Control):
        def poll(self, state):  # type: ignore[no-untyped-def]
            values = state.load.history["axial_stress"].values
            if len(values) and values[-1] > stress:
                self.request_stop(15)  # at this chunk boundary
            super().poll(state)

    try:
        ucs(spec, control=StopAt())
    except Interrupted as stop:
        return float(stop.state.load.history["axial_stress"].values[-1])
    raise RuntimeError(f"the test ended before {stress / 1e6} MPa")


def stopped_at(rock: gbmpp.Rock, seed: int, fraction: float, peak: float) -> gbmpp.Specimen:
    """The specimen of `seed` loaded until its axial stress first exceeds fraction × peak."""
    spec = gbmpp.make_specimen(rock, width=0.025, height=0.05, seed=seed, threads=1)
    load_until(spec, fraction * peak)
    return spec


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[11, 12])
    ap.add_argument("--stops", type=float, nargs="+", default=[0.10, 0.15, 0.20])
    args = ap.parse_args()
    rock = gbmpp.rocks.get("ldb-granite")
    print("seed, stop/peak, cracks, joints, facets, joints per facet (median), between-facet")
    print("share of variance, tension quantiles 0.99 and max of joints and of facet means (MPa),")
    print("joints and facets above 0.5 sj_ten, facet |n_y| median (all; above 0.5 sj_ten)")
    for seed in args.seeds:
        full = ucs(gbmpp.make_specimen(rock, width=0.025, height=0.05, seed=seed, threads=1))
        peak = full.summary["peak_stress_pa"]
        for fraction in args.stops:
            spec = stopped_at(rock, seed, fraction, peak)
            t = facet_table(spec)
            half = 0.5 * np.median(t["ten"])
            hot = t["facet_mean"] > half
            q = [np.quantile(t["sigma"], 0.99), t["sigma"].max()]
            qf = [np.quantile(t["facet_mean"], 0.99), t["facet_mean"].max()]
            print(
                f"{seed}, {fraction:.2f}, {spec.sim.crack_counts()['cracks']}, {len(t['sigma'])}, "
                f"{len(t['facet_mean'])}, {np.median(np.bincount(t['facet'])):.0f}, "
                f"{between_share(t['sigma'], t['facet']):.2f}, "
                f"{q[0] / 1e6:.2f} {q[1] / 1e6:.2f}, {qf[0] / 1e6:.2f} {qf[1] / 1e6:.2f}, "
                f"{np.sum(t['sigma'] > half)} {np.sum(hot)}, "
                f"{np.median(t['facet_ny']):.2f} {np.median(t['facet_ny'][hot]):.2f}",
                flush=True,
            )


if __name__ == "__main__":
    main()
