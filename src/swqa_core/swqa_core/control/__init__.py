"""Control laws as steppers with explicit state, flown offline and in the loop alike."""
