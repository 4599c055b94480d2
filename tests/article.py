"""The numbers printed in Brach & Brach (2007), kept as the article prints them.

Each entry maps a result path (as in ``crashcalc.case.solve`` output) to the
printed text; the test reads the precision from the text itself. Values the
article prints wrongly are in MISPRINTS with the evidence, and are tested as
such (our value, the sheet's value, and why the two differ).
"""

# Part 1, Example 1 (f1 = f2 = 0.70), text of p. 2: d, V, v.
COLM_EXAMPLE1 = {
    "travel_distance.0": "66.84", "travel_distance.1": "48.17",
    "separation_speed.0": "54.9", "separation_speed_mph.0": "37.4",
    "separation_speed.1": "46.6", "separation_speed_mph.1": "31.8",
    "impact_speed.0": "65.4", "impact_speed_mph.0": "44.6",
    "impact_speed.1": "77.5", "impact_speed_mph.1": "52.8",
    # equations.md: the article's own equations give -0.054 (it prints -0.14, see MISPRINTS)
    "restitution": "-0.054",
}

# Fig. 3, the COLM sheet of Example 1 continued.
FIG3 = {
    "drag_factor.0": "0.56", "drag_factor.1": "0.70",
    "travel_distance.0": "66.84", "travel_distance.1": "48.17",
    "mass.0": "77.70", "mass.1": "77.70", "gravity": "32.17",
    "separation_speed.0": "49.25", "separation_speed_mph.0": "33.58",
    "separation_speed.1": "46.58", "separation_speed_mph.1": "31.76",
    "departure_angle.0": "51.1", "departure_angle.1": "48.4",
    "separation_velocity.0.0": "30.95", "separation_velocity.0.1": "38.32",
    "separation_velocity.1.0": "30.95", "separation_velocity.1.1": "34.81",
    "impact_speed.0": "61.89", "impact_speed_mph.0": "42.2",
    "impact_speed.1": "73.13", "impact_speed_mph.1": "49.9",
    "approach_angle.0": "0.0", "approach_angle.1": "90.0",
    "impact_velocity.0.0": "61.89", "impact_velocity.0.1": "0.00",
    "impact_velocity.1.0": "0.00", "impact_velocity.1.1": "73.13",
    "delta_v.0": "49.25", "delta_v.1": "49.25",
    "restitution": "0.00", "impulse_ratio": "-1.24", "critical_impulse_ratio": "-1.18",
    "energy.initial": "356,608.0", "energy.final": "178,542.4", "energy.loss": "178,065.6",
    "energy.loss_pct": "49.9", "crush_angle": "0.0",
    "impact_velocity_nt.0.0": "61.89", "impact_velocity_nt.0.1": "0.00",
    "impact_velocity_nt.1.0": "0.00", "impact_velocity_nt.1.1": "73.13",
    "separation_velocity_nt.0.0": "30.95", "separation_velocity_nt.0.1": "38.32",
    "separation_velocity_nt.1.0": "30.95", "separation_velocity_nt.1.1": "34.81",
}
# Fig. 3 cells in scientific notation: det, R1 (x momentum), R2 (y momentum).
FIG3_SCI = {"determinant": "6.04E+03", "momentum.0": "4.81E+03", "momentum.1": "5.68E+03"}
# Fig. 3 angles in radians: phi1, phi2, theta1, theta2.
FIG3_RAD = {"departure_angle.0": "0.89", "departure_angle.1": "0.84",
            "approach_angle.0": "0.00", "approach_angle.1": "1.57"}

# Part 1, Example 1 continued, text after Fig. 4: impulse direction and PDOF.
COLM_CONTINUED_TEXT = {"impulse.direction": "128.9", "pdof.0": "51.1", "pdof.1": "-38.9",
                       "impulse_ratio": "-1.238"}

_PIM_INITIAL = {
    "initial_velocity.0.0": "61.90", "initial_velocity.0.1": "0.00", "initial_yaw_rate.0": "0.00",
    "initial_speed.0": "61.90", "initial_velocity_nt.0.0": "61.90", "initial_velocity_nt.0.1": "0.00",
    "initial_velocity_c_nt.0.0": "61.90", "initial_velocity_c_nt.0.1": "0.00",
    "initial_velocity.1.0": "0.00", "initial_velocity.1.1": "73.14", "initial_yaw_rate.1": "0.00",
    "initial_speed.1": "73.14", "initial_velocity_nt.1.0": "0.00", "initial_velocity_nt.1.1": "73.14",
    "initial_velocity_c_nt.1.0": "0.00", "initial_velocity_c_nt.1.1": "73.14",
    "initial_speed_mph.0": "42.2", "initial_speed_mph.1": "49.9",
    "energy.initial": "356,730.5",
    "reduced_mass": "38.855", "radius_of_gyration_squared.0": "20.268",
    "radius_of_gyration_squared.1": "20.268",
    "closing_velocity.1": "73.140", "velocity_ratio": "-1.182",
    "restitution": "0.000", "impulse_ratio_pct": "100.0", "crush_angle": "0.000",
    "mass.0": "77.71", "mass.1": "77.71", "yaw_inertia.0": "1575.00", "yaw_inertia.1": "1575.00",
    "impact_distance.0": "7.10", "impact_angle.0": "0.00", "heading.1": "90.00",
}

# Fig. 8, the PIM sheet of Example 1 revisited.
FIG8 = {
    **_PIM_INITIAL,
    "impulse_ratio": "-0.490", "critical_impulse_ratio": "-0.490", "q": "1.000",
    "closing_velocity.0": "-61.900",
    "lever_arms.a": "0.000", "lever_arms.b": "-2.600", "lever_arms.c": "0.000", "lever_arms.d": "-7.100",
    "lever_arms.e": "-3.480", "lever_arms.f": "-1.275",
    "A": "1.000", "B": "0.000", "C": "1.410", "D": "2.410",
    "impact_distance.1": "2.60", "impact_angle.1": "90.00",
    "velocity.0.0": "30.95", "velocity.0.1": "15.17", "yaw_rate.0": "304.52", "speed.0": "34.47",
    "velocity_nt.0.0": "30.95", "velocity_nt.0.1": "15.17",
    "velocity_c_nt.0.0": "30.95", "velocity_c_nt.0.1": "52.91",
    "velocity.1.0": "30.95", "velocity.1.1": "57.97", "yaw_rate.1": "111.51", "speed.1": "65.71",
    "velocity_nt.1.0": "30.95", "velocity_nt.1.1": "57.97",
    "velocity_c_nt.1.0": "30.95", "velocity_c_nt.1.1": "52.91",
    "speed_mph.0": "23.5", "speed_mph.1": "44.8",
    "energy.final": "239,175.5", "energy.loss": "117,555.0", "energy.loss_pct": "33.0",
    "energy.normal": "74,438.6", "energy.normal_pct": "20.9",
    "energy.tangential": "43,116.4", "energy.tangential_pct": "12.1",
    # B = 0: the range of the split is a single point, as the sheet's two equal columns show
    "energy.normal_range.0": "74,438.6", "energy.normal_range.1": "74,438.6",
    "energy.tangential_range.0": "43,116.4", "energy.tangential_range.1": "43,116.4",
    "impulse.x": "-2405.1", "impulse.y": "1179.0", "impulse.n": "-2405.1", "impulse.t": "1179.0",
    # the OCR shows "2678" cut at the cell edge; the same cell of Fig. 10 shows one decimal
    "impulse.magnitude": "2678.6",
    "pdof.0": "26.1", "pdof.1": "-63.9",
}

# Fig. 10, the PIM sheet of Example 2.
FIG10 = {
    **_PIM_INITIAL,
    "impulse_ratio": "-1.041", "critical_impulse_ratio": "-1.041", "q": "0.411",
    "lever_arms.a": "-6.459", "lever_arms.b": "-2.428", "lever_arms.c": "0.000", "lever_arms.d": "-7.100",
    "lever_arms.e": "-7.390", "lever_arms.f": "-8.986",
    "A": "2.029", "B": "0.387", "C": "1.389", "D": "2.389",
    "impact_distance.1": "6.90", "impact_angle.1": "159.40",
    "velocity.0.0": "49.17", "velocity.0.1": "13.25", "yaw_rate.0": "265.88", "speed.0": "50.93",
    "velocity_nt.0.0": "49.17", "velocity_nt.0.1": "13.25",
    "velocity_c_nt.0.0": "49.17", "velocity_c_nt.0.1": "46.19",
    "velocity.1.0": "12.73", "velocity.1.1": "59.89", "yaw_rate.1": "323.30", "speed.1": "61.23",
    "velocity_nt.1.0": "12.73", "velocity_nt.1.1": "59.89",
    "speed_mph.0": "34.7", "speed_mph.1": "41.7",
    "delta_v.0": "18.4", "delta_v.1": "18.4", "delta_v_mph.0": "12.5", "delta_v_mph.1": "12.5",
    "energy.final": "288,473.7", "energy.loss": "68,256.7", "energy.loss_pct": "19.1",
    "energy.normal": "30,611.2", "energy.normal_pct": "8.6",
    "energy.tangential": "37,645.5", "energy.tangential_pct": "10.6",
    "impulse.x": "-989.1", "impulse.y": "1029.4", "impulse.n": "-989.1", "impulse.t": "1029.4",
    "impulse.magnitude": "1427.6",
    "pdof.0": "46.1", "pdof.1": "-43.9",
}
# Fig. 10's second column of the energy split, whose formula the article does not give.
FIG10_SECOND_SPLIT = {"normal": 27_894.3, "tangential": 40_362.4}

# Table 1: point mass (Example 1 continued) and planar Examples 1 and 2.
TABLE1 = {
    "colm": {"separation_velocity_nt.0.0": "30.95", "separation_velocity_nt.0.1": "38.32",
             "separation_velocity_nt.1.0": "30.95", "separation_velocity_nt.1.1": "34.81",
             "energy.loss_pct": "50", "delta_v.0": "49.3", "delta_v.1": "49.3",
             "pdof.0": "51.1", "pdof.1": "-38.9"},
    "pim1": {"velocity_nt.0.0": "30.95", "velocity_nt.0.1": "15.17", "velocity_nt.1.0": "30.95",
             "velocity_nt.1.1": "57.97", "yaw_rate.0": "304.5", "yaw_rate.1": "111.5",
             "energy.loss": "117555", "energy.loss_pct": "33", "delta_v.0": "34.5", "delta_v.1": "34.5",
             "impulse.t": "1179", "pdof.0": "26.1", "pdof.1": "-63.9"},
    "pim2": {"velocity_nt.0.0": "49.17", "velocity_nt.0.1": "13.25", "velocity_nt.1.0": "12.73",
             "velocity_nt.1.1": "59.89", "yaw_rate.0": "265.9", "yaw_rate.1": "323.3",
             "energy.loss": "68257", "energy.loss_pct": "19.1", "delta_v.0": "18.4", "delta_v.1": "18.4",
             "impulse.t": "1029", "pdof.0": "46.1", "pdof.1": "-43.9"},
}

# Printed values that do not follow from the article's own inputs, with the value
# they should have had and where that value is printed instead.
MISPRINTS = {
    "restitution, Example 1 text": {"printed": -0.14, "computed": -0.054,
        "why": "(24.57 - 18.64)/(43.21 - 0.0) matches no quantity of Example 1; Eq. 7 with Gamma = 0 gives -0.054"},
    "V1, Example 1 continued text": {"printed": 49.28, "computed": 49.25,
        "why": "the sheet (Fig. 3) prints 49.25; 49.28 would need f1 = 0.5646"},
    "KE loss, Table 1 point mass and text Eq. 12": {"printed": 178_103, "computed": 178_065.6,
        "why": "Fig. 3 prints 178,065.6 as Initial - Final; Eq. 12 equals that difference exactly"},
    "P_n, Table 1 point mass": {"printed": -2404, "computed": -2404.5,
        "why": "-m2 V2x = -2404.52 lb-s with the sheet's m = 77.70; it sits on the rounding edge"},
    "P_t, Table 1 point mass": {"printed": 3318, "computed": 2977.3,
        "why": "3316.9 is P_t of the f1 = 0.70 solution; the text itself gives 2977.93 for this column"},
    "P_n, Table 1 planar Example 1": {"printed": -2401, "computed": -2405.1,
        "why": "Fig. 8 prints P_n = -2405.1"},
    "P_n, Table 1 planar Example 2": {"printed": -969, "computed": -989.1,
        "why": "Fig. 10 prints P_n = -989.1"},
    "pdof_2, Fig. 8 OCR": {"printed": -63.1, "computed": -63.9,
        "why": "Table 1 prints -63.9 for the same cell"},
}
