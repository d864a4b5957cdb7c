"""What the grain facets' tension depends on (exploratory, issue 19; examples/facet_tension.py
for the measurement): the 25 x 50 mm `ldb-granite` UCS specimen of one seed, loaded at the UCS
defaults and stopped at the first chunk past each axial stress, for rocks that change one thing:

- preset: `ldb-granite` itself;
- uniform-bonds: every mineral with plagioclase's bond (no stiffness or strength contrast);
- sj-k-x4, sj-k-div4: the smooth joints' sj_kn and sj_ks times 4 and divided by 4;
- r135: R_min 0.135 mm instead of 0.191 (twice the discs, the same grains).

    python examples/facet_tension_cases.py --seed 11 --stresses 20 30

Every case keeps the preset's grains (its grain seed). Prints, per case and stop: the cracks so
far, the between-facet share of the joints' stress variance, the most tensile joint's and
facet's tension and the facets' 99th percentile over the axial stress, and the facets past half
of sj_ten.
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np
from facet_tension import between_share, facet_table, load_until

import gbmpp
from gbmpp.genesis.specimen import default_grain_seed

WIDTH, HEIGHT = 0.025, 0.05


def cases(base: gbmpp.Rock) -> dict[str, gbmpp.Rock]:
    bond = base.minerals[2].bond  # plagioclase's
    joint = base.joint
    return {
        "preset": base,
        "uniform-bonds": dataclasses.replace(
            base, minerals=tuple(dataclasses.replace(m, bond=bond) for m in base.minerals)
        ),
        "sj-k-x4": dataclasses.replace(
            base, joint=dataclasses.replace(joint, sj_kn=joint.sj_kn * 4, sj_ks=joint.sj_ks * 4)
        ),
        "sj-k-div4": dataclasses.replace(
            base, joint=dataclasses.replace(joint, sj_kn=joint.sj_kn / 4, sj_ks=joint.sj_ks / 4)
        ),
        "r135": dataclasses.replace(base, radius_min=0.135e-3),
    }


def loaded_to(rock: gbmpp.Rock, seed: int, grain_seed: int, stress: float, grains: str):
    """The specimen stopped at the first chunk past axial `stress` (Pa), and that stress."""
    spec = gbmpp.make_specimen(
        rock,
        width=WIDTH,
        height=HEIGHT,
        seed=seed,
        grain_seed=grain_seed,
        grain_method=grains,
        threads=1,
    )
    return spec, load_until(spec, stress)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--stresses", type=float, nargs="+", default=[20.0, 30.0], help="MPa")
    ap.add_argument("--cases", nargs="+", default=None, help="default: all")
    ap.add_argument("--grains", default="voids", help="grain method (voids, laguerre)")
    args = ap.parse_args()
    base = gbmpp.rocks.get("ldb-granite")
    grain_seed = default_grain_seed(base, args.seed, WIDTH, HEIGHT)
    table = cases(base)
    for name in args.cases or list(table):
        for target in args.stresses:
            spec, axial = loaded_to(table[name], args.seed, grain_seed, target * 1e6, args.grains)
            t = facet_table(spec)
            hot = int(np.sum(t["facet_mean"] > 0.5 * np.median(t["ten"])))
            print(
                f"{name}, {args.grains} grains, seed {args.seed}, axial {axial / 1e6:.1f} MPa: "
                f"cracks {spec.sim.crack_counts()['cracks']}, between-facet share "
                f"{between_share(t['sigma'], t['facet']):.2f}, tension / axial: joint max "
                f"{t['sigma'].max() / axial:.3f}, facet max {t['facet_mean'].max() / axial:.3f}, "
                f"facet 99 % {np.quantile(t['facet_mean'], 0.99) / axial:.3f}; facets past "
                f"half sj_ten {hot}",
                flush=True,
            )


if __name__ == "__main__":
    main()
