"""The HTML report: one section per stage, from whatever artefacts exist."""
