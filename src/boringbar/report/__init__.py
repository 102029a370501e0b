"""Presentation: text tables now; plots and HTML reports later."""
