"""A boring bar in its holder, with its measurement layout: one description for every model.

:class:`~boringbar.description.model.BarDescription` holds the bar (section and material),
the holder (clamped length, screw planes, screws, seating), where the transducers, the
excitation and the tool sit, and the joint law the twin simulates.  It is read from TOML
(:func:`~boringbar.description.toml.load_description`) or built from one of the report's
six setups (:func:`~boringbar.description.presets.setup_description`), and every twin
command takes either.
"""
