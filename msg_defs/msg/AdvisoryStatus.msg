# Validity of one advisory, so a mission system can show it, flag it or reject it.
uint8 VALID=0      # computed from fresh, in-envelope inputs
uint8 DEGRADED=1   # computed, but an input is questionable (reason says which)
uint8 INVALID=2    # not computed or not to be used (reason says why)

uint8 validity
string reason      # in words: why DEGRADED/INVALID; for VALID, notes for the crew (may be empty)
