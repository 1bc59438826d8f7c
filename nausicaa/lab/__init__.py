"""The lab's data sources as stages: updraft measurements and throw records, from disk or the virtual arena."""
