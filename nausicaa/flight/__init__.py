"""In flight: the state estimator, the runtime loop, bundles and flight logs (throw records)."""
