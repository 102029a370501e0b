"""Experimental modal analysis: MIF, PolyLSCE, p-LSCF, stability, LSFD, the choice of modes.

The vocabulary it shares with :mod:`boringbar.modes` (poles, MAC, mode shapes and angles)
lives below both, in :mod:`boringbar.poles`, :mod:`boringbar.mac` and
:mod:`boringbar.shapes`.
"""
