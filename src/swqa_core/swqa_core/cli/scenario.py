"""swqa-scenario: the scenario keys, and any scenario resolved.

    swqa-scenario keys [--markdown]                 every key: type, unit, default, range, doc
    swqa-scenario show S2 [--set k=v ...] [--sources]   the resolved scenario as YAML
    swqa-scenario params S2 [--set k=v ...]         the same as a ROS 2 --params-file

``show`` writes a scenario file that needs nothing else (fly it by path); ``params``
writes what swqa-run hands every node, for starting the nodes by hand with
``--ros-args --params-file``. Exit 2, with the key and where its value came from, for an
invalid scenario.
"""

import argparse
import sys

import yaml

from ..analysis.docblocks import update_blocks
from ..errors import SwqaError
from ..scenario import load_scenario, nested, scenario_keys, to_yaml
from ..schema import describe

__all__ = ["main", "keys_markdown", "ros_params_yaml"]


def _default_text(key):
    if key.follows:
        return f"= {key.follows}"
    return _value_text(key.default) + "".join(f"; {name}: {_value_text(value)}"
                                              for name, value in key.presets)


def _value_text(value):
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


def ros_params_yaml(scenario, node="/**"):
    """A ROS 2 parameters file that sets every key of ``scenario`` (and ``scenario: ''``,
    so a node reads nothing else)."""
    params = {"scenario": ""}
    params.update(nested(scenario.flat()))
    return yaml.safe_dump({node: {"ros__parameters": params}}, sort_keys=False,
                          default_flow_style=None, width=100)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="swqa-scenario", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    k = sub.add_parser("keys", help="list every scenario key")
    k.add_argument("--markdown", action="store_true", help="as the table of docs/scenarios.md")
    k.add_argument("--update-doc", metavar="PATH",
                   help="rewrite the generated key table of this file (docs/scenarios.md)")
    for name in ("show", "params"):
        p = sub.add_parser(name, help=f"{name} a resolved scenario")
        p.add_argument("scenario", help="name under config/scenarios/ or YAML path")
        p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
        if name == "show":
            p.add_argument("--sources", action="store_true",
                           help="list where each value that is not a default comes from")
    args = parser.parse_args(argv)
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
    if args.command == "params":
        print(ros_params_yaml(scenario), end="")
        return 0
    print(to_yaml(scenario), end="")
    if args.sources:
        print("# where the values come from (all others: their defaults)")
        for name, origin in scenario.sources.items():
            if origin != "default":
                print(f"#   {name}: {origin}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
