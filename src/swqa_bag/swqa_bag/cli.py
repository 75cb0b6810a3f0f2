"""swqa-bag: look at a bag, and repair one whose recorder was killed. No ROS needed.

    swqa-bag info BAG        topics, message counts, duration; intact or how much of it
                             could be recovered
    swqa-bag reindex BAG     rewrite the .mcap summary and metadata.yaml from what can be
                             recovered (like ``ros2 bag reindex``); the old file is kept
                             as <name>_0.mcap.damaged

BAG is a bag directory or its .mcap file. Exit 0 on success; a bag that cannot be read:
exit 2 and one line ``swqa-bag: <file>: <problem>``.
"""

import argparse
import sys
from datetime import datetime, timezone

from swqa_graph.exit_codes import ExitCode

from .bag_reader import BagError, McapScan, bag_file, read_metadata_yaml
from .reindex import reindex

__all__ = ["main", "info_lines"]


def info_lines(bag):
    """What ``swqa-bag info`` prints about ``bag``: a list of lines."""
    file = bag_file(bag)
    scan = McapScan(file).read()
    meta_file = file.parent / "metadata.yaml"
    try:
        meta = "present" if read_metadata_yaml(meta_file) else "missing (swqa-bag reindex writes it)"
    except BagError as exc:
        meta = f"invalid ({exc.problem}; swqa-bag reindex rewrites it)"
    spans = list(scan.times.values())
    lines = [f"file:          {file} ({scan.size} bytes, {scan.chunks} chunks, "
             f"compression {scan.compression or 'none'})",
             f"state:         {'intact' if scan.recovery is None else 'recovered: ' + scan.recovery}",
             f"metadata.yaml: {meta}"]
    if spans:
        first, last = min(s[0] for s in spans), max(s[1] for s in spans)
        start = datetime.fromtimestamp(first / 1e9, tz=timezone.utc).isoformat(timespec="milliseconds")
        lines.append(f"messages:      {scan.message_count} over {(last - first) / 1e9:.3f} s, "
                     f"from {start}")
    else:
        lines.append("messages:      0")
    lines.append(f"records:       {', '.join(m.name for m in scan.metadata) or '-'}")
    lines.append("topics:")
    width = max((len(c.topic) for c in scan.channels.values()), default=0)
    for cid, channel in sorted(scan.channels.items()):
        schema = scan.schemas.get(channel.schema_id)
        lines.append(f"  {channel.topic:<{width}}  {scan.counts.get(cid, 0):>7}  "
                     f"{schema.name if schema else '-'}")
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(prog="swqa-bag", description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog=__doc__.split("\n\n", 1)[1])
    commands = parser.add_subparsers(dest="command", required=True)
    for name, text in (("info", "topics, counts, duration, how much was recovered"),
                       ("reindex", "rewrite the summary and metadata.yaml of a damaged bag")):
        commands.add_parser(name, help=text).add_argument("bag", help="bag directory or .mcap file")
    args = parser.parse_args(argv)
    try:
        if args.command == "info":
            print("\n".join(info_lines(args.bag)))
        else:
            print(reindex(args.bag)["summary"])
    except BagError as exc:
        print(f"swqa-bag: {exc}", file=sys.stderr)
        return ExitCode.BAD_INPUT
    return ExitCode.OK


if __name__ == "__main__":
    sys.exit(main())
