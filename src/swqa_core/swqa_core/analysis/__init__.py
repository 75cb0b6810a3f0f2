"""Analysis: flight metrics, the no-fall criterion, summaries and the reproduction report."""
