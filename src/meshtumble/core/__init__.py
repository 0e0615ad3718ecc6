"""Pure numeric core: functions on numpy arrays in SI units. No I/O, no printing, no unit strings."""
