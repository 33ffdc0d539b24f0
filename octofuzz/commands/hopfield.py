# SPDX-License-Identifier: MIT
"""``octofuzz hopfield``: recall one curb vector and print the repaint decision."""

from __future__ import annotations

import json
import re

from octofuzz.golden.errors import UserError
from octofuzz.golden.hopfield import MODES, recall, recognised_memory
from octofuzz.golden.hopfield_spec import load_hopfield_spec

__all__ = ["parse_vector", "register", "run"]


def parse_vector(text: str, neurons: int) -> tuple[int, ...]:
    """``"0,-1,1"`` (optionally in brackets) as a tuple; UserError names the problem."""
    body = text.strip().removeprefix("[").removesuffix("]")
    items = [item.strip() for item in body.split(",")]
    values = []
    for i, item in enumerate(items):
        if item not in ("-1", "0", "1", "+1"):
            raise UserError(f"--input: position {i} is {item!r}: each value must be -1, 0 or 1")
        values.append(int(item))
    if len(values) != neurons:
        raise UserError(f"--input: {len(values)} values given, the network has {neurons} neurons")
    return tuple(values)


def _format_vector(values) -> str:
    return "[" + ", ".join(str(v) for v in values) + "]"


def run(args) -> int:
    spec = load_hopfield_spec(args.spec)
    vector = parse_vector(args.input, spec.neurons)
    result = recall(spec, vector, mode=args.mode)
    if args.json:
        doc = {
            "state": list(result.state),
            "iterations": result.iterations,
            "converged": result.converged,
            "repaint": [{"index": i, "colour": c} for i, c in result.repaint],
        }
        print(json.dumps(doc))
        return 0
    memory = recognised_memory(spec, result.state)
    if memory is not None:
        recognised = f"memory {memory} {_format_vector(spec.memories[memory])}"
    else:
        recognised = "none (not a stored memory)"
    if not result.converged:
        decision = f"none: no convergence within {spec.max_iterations} iterations"
    elif result.repaint:
        decision = ", ".join(f"block {i} -> {c}" for i, c in result.repaint)
    else:
        decision = "none: every block already matches"
    lines = [
        f"network     {spec.name} ({spec.neurons} neurons, {len(spec.memories)} memories),"
        f" {args.mode} update",
        f"input       {_format_vector(vector)}",
        f"state       {_format_vector(result.state)}",
        f"iterations  {result.iterations}",
        f"converged   {'yes' if result.converged else 'no'}",
        f"recognised  {recognised}",
        f"repaint     {decision}",
    ]
    print("\n".join(lines))
    return 0


def register(tree) -> None:
    parser = tree.add(
        ("hopfield",),
        help="recall a ternary curb vector with the Hopfield network and print the decision",
    )
    parser.add_argument(
        "--spec",
        default="hopfield-paper",
        help="Hopfield spec TOML or built-in name (default: hopfield-paper)",
    )
    parser.add_argument(
        "--input",
        required=True,
        metavar="V0,V1,...",
        help="one value per neuron: 1 white, -1 black, 0 erased/grey, e.g. -1,0,1",
    )
    # argparse takes "-1,0,1" for an unknown option; let a comma list of integers through
    # as a value (the parser has no option that looks like a number, so nothing is shadowed).
    parser._negative_number_matcher = re.compile(r"^-\d+$|^-\d*\.\d+$|^-\d+(,\s*[-+]?\d+)+$")
    parser.add_argument("--mode", choices=MODES, default="sync", help="update mode (default sync)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(func=run)
