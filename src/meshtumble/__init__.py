"""meshtumble: from a CAD part to its mass properties and its torque-free tumbling."""

__version__ = "0.1.0"
