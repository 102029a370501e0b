"""Experimental modal analysis: MIF, PolyLSCE, p-LSCF, stability, LSFD, MAC, mode angles."""
