"""Reports that fly scenarios and campaigns to write the generated blocks of docs/: the
top layer of swqa_core (it imports every other; none imports it)."""
