"""Command-line tools of swqa_core (swqa-simulate, swqa-reproduce, swqa-scenario)."""
