"""Drivers and rig files: mocap receivers, the serial PPM bridge client, bridge firmware, rig/arena YAML."""
