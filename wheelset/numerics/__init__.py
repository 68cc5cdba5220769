"""Generic numerics: vector fields, compiled flows, shooting, continuation, normal forms (no railways)."""
