"""Published values of the report (Akesson et al. 2007), the acceptance targets.

Frequencies in Hz, areas in m^2, inertias in m^4, stiffness in N/m and N m/rad,
forces in N.  Each frequency table maps preset name -> direction -> (f1, f2, f3).
"""

TABLE_2_5 = {  # screw size -> (A, I, kT, kR) for one screw, 1.5 mm overhang, E = 200 GPa
    "M8": (3.661e-5, 1.067e-10, 4.881e9, 1.422e4),
    "M10": (5.799e-5, 2.676e-10, 7.732e9, 3.568e4),
}

TABLE_2_6_TORQUES = (10.0, 15.0, 20.0, 25.0, 30.0)  # N m
TABLE_2_6 = {  # screw size -> preload (N) per torque, mu_c = mu_T = 0.14
    "M8": (9.81e3, 14.71e3, 19.61e3, 24.52e3, 29.42e3),
    "M10": (7.88e3, 11.81e3, 15.75e3, 19.69e3, 23.63e3),
}

TABLE_3_11 = {
    "fixed-free": {"y": (698.33, 4376.36, 12253.94), "x": (698.11, 4374.98, 12250.08)},
}

TABLE_3_12 = {
    "pinned-4": {"y": (527.47, 3390.18, 9539.40), "x": (527.30, 3389.11, 9536.39)},
    "pinned-6": {"y": (566.92, 3575.59, 10058.76), "x": (566.74, 3574.46, 10055.59)},
}

TABLE_3_13 = {
    "elastic-4-M8": {"y": (519.43, 3303.79, 9257.16), "x": (519.27, 3302.81, 9254.48)},
    "elastic-6-M8": {"y": (532.09, 3335.17, 9278.08), "x": (531.94, 3334.20, 9275.46)},
    "elastic-4-M10": {"y": (525.24, 3346.84, 9404.65), "x": (525.08, 3345.83, 9401.83)},
    "elastic-6-M10": {"y": (541.52, 3398.74, 9484.36), "x": (541.36, 3397.74, 9481.62)},
}

FREQUENCY_TABLES = {"3.11": TABLE_3_11, "3.12": TABLE_3_12, "3.13": TABLE_3_13}
