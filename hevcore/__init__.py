"""hevcore: sizing hybrid powertrains for automated vehicles.

The library behind the dashboard and the command line: vehicle and powertrain models of a 2015 Ford Escape
1.6L EcoBoost and its P2 parallel hybrids, the drive-cycle library, automated-vehicle twins, globally optimal
energy management by dynamic programming, and the study that sweeps motor sizes over real-world trips.
"""

__version__ = "0.1.0"

# Bump whenever a change to the powertrain model, optimiser or study alters computed numbers; cached and shipped
# study results are keyed by it (automated-vehicle twins have their own version in hevcore.av.twin_cache).
MODEL_VERSION = "3"
