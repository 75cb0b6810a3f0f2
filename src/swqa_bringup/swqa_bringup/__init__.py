"""Scenario runner and analysis tools of the SWQA SIL bench."""
