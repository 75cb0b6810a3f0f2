"""swqa-scenario: the scenario keys, and any scenario resolved.

    swqa-scenario keys [--markdown]                 every key: type, unit, default, range, doc
    swqa-scenario show S2 [--set k=v ...] [--sources]   the resolved scenario as YAML

``show`` writes a scenario file that needs nothing else (fly it by path). The same as a
ROS 2 ``--params-file``, what swqa-run hands every node: ``swqa-params`` (swqa_bringup).
Exit 2, with the key and where its value came from, for an invalid scenario.
"""

import argparse
import sys

from ..analysis.docblocks import update_blocks
from ..errors import SwqaError
from ..scenario import load_scenario, scenario_keys, to_yaml
from ..schema import describe

__all__ = ["main", "keys_markdown"]


def _default_text(key):
    if key.follows:
        return f"= {key.follows}"
    value = key.default
    if isinstance(value, tuple):
        return "[" + ", ".join(f"{v:g}" for v in value) + "]"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value) if value != "" else '""'


def keys_markdown():
    """The key table of docs/scenarios.md (generated, checked for staleness)."""
    lines = ["| key | type | unit | default | allowed | description |",
             "|---|---|---|---|---|---|"]
    for key in scenario_keys().values():
        if key.name.startswith("design.aircraft."):
            continue                      # one row for the whole mirror, below
        lines.append(f"| `{key.name}` | {key.kind} | {key.unit} | {_default_text(key)} | "
                     f"{key.range_text()} | {key.doc} |")
    lines.append("| `design.aircraft.*` | | | = `aircraft.*` | as `aircraft.*` | the aircraft "
                 "as the controller's design model knows it; each key follows the real "
                 "aircraft's unless set |")
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(prog="swqa-scenario", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    k = sub.add_parser("keys", help="list every scenario key")
    k.add_argument("--markdown", action="store_true", help="as the table of docs/scenarios.md")
    k.add_argument("--update-doc", metavar="PATH",
                   help="rewrite the generated key table of this file (docs/scenarios.md)")
    p = sub.add_parser("show", help="show a resolved scenario")
    p.add_argument("scenario", help="name under config/scenarios/ or YAML path")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    p.add_argument("--sources", action="store_true",
                   help="list where each value that is not a default comes from")
    sub.add_parser("params", help="moved: swqa-params SCENARIO writes the params file",
                   add_help=False, prefix_chars="\0").add_argument("rest", nargs="*")
    args = parser.parse_args(argv)
    if args.command == "params":
        print("swqa-scenario: the ROS params file is now written by swqa-params SCENARIO "
              "[--set ...] (swqa_bringup)", file=sys.stderr)
        return 2
    if args.command == "keys":
        if args.update_doc:
            update_blocks(args.update_doc, {"keys": keys_markdown()})
            return 0
        if args.markdown:
            print("\n".join(keys_markdown()))
        else:
            for key in scenario_keys().values():
                print(f"{key.name:34s} {key.kind:6s} {_default_text(key):>12s}  {describe(key)}")
        return 0
    try:
        scenario = load_scenario(args.scenario, sets=args.set)
    except (SwqaError, FileNotFoundError) as exc:
        print(f"swqa-scenario: {exc}", file=sys.stderr)
        return 2
    print(to_yaml(scenario), end="")
    if args.sources:
        print("# where the values come from (all others: their defaults)")
        for name, origin in scenario.sources.items():
            if origin != "default":
                print(f"#   {name}: {origin}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
