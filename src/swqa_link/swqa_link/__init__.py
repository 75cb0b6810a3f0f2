"""Link emulation of the SWQA SIL bench: a relay that delays, loses and reorders one topic."""
