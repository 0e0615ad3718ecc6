"""``meshtumble materials``: the built-in material library."""

from __future__ import annotations

import argparse
import json

HELP = "list the built-in materials, their densities and sources"


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print a JSON list")


def run(args: argparse.Namespace) -> int:
    from ..materials import MATERIALS

    if args.json:
        print(
            json.dumps(
                [
                    {"name": m.name, "density_kg_m3": m.density, "aliases": list(m.aliases), "source": m.source}
                    for m in MATERIALS
                ],
                indent=2,
            )
        )
        return 0
    width = max(len(m.name) for m in MATERIALS)
    print(f"{'material':<{width}}  {'g/cm³':>7}  {'kg/m³':>7}  aliases; source")
    for m in MATERIALS:
        print(
            f"{m.name:<{width}}  {m.density / 1000:>7.4g}  {m.density:>7.5g}  {', '.join(m.aliases) or '-'}; {m.source}"
        )
    return 0
