"""Generated doc blocks: what counts as current (swqa_core.analysis.docblocks)."""

from swqa_core.analysis.docblocks import same_printout, stale_blocks, update_blocks


def test_a_rounding_flip_in_the_last_digit_is_current():
    assert same_printout("| S2 | 0.20583 | 15.05 |", "| S2 | 0.20584 | 15.04 |")
    assert same_printout("x = 1.20e-05 m", "x = 1.21e-05 m")
    assert same_printout("| -0.000 |", "|  0.000 |")      # about 0, padding follows


def test_a_real_change_is_stale():
    assert not same_printout("| S2 | 0.20583 |", "| S2 | 0.20585 |")   # two units
    assert not same_printout("x = 1.20e-05 m", "x = 1.22e-05 m")
    assert not same_printout("no fall 85/200", "no fall 86/200")       # integers exact
    assert not same_printout("final V 15.05 m/s", "final V 15.05 km/h")
    assert not same_printout("1.2 and 1.3", "1.2")


def test_stale_blocks_reads_the_markers(tmp_path):
    doc = tmp_path / "doc.md"
    doc.write_text("intro\n<!-- BEGIN t -->\nold 1.000\n<!-- END t -->\nend\n")
    assert stale_blocks(doc, {"t": ["old 1.001"]}) == []
    assert stale_blocks(doc, {"t": ["old 1.002"], "missing": ["x"]}) == ["t", "missing"]
    update_blocks(doc, {"t": ["new 2.5"]})
    assert doc.read_text() == "intro\n<!-- BEGIN t -->\nnew 2.5\n<!-- END t -->\nend\n"
