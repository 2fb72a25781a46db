"""Performance benchmark: the scaled rockfall scene, timed per disc and per step."""
