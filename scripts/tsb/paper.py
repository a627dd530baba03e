"""The numbers THE-SEAN (Xiong et al., 2025; ../shared/paper/THE-SEAN.tex) prints, copied verbatim.

Values are kept as the strings the paper prints ("100", "20", "509", "75.90") so that the tables can
show them exactly; `num()` converts. Table numbering follows the issue (I: accuracy, II: trigger
rates, III: ablation, IV: operations); the LaTeX labels are given per table. In the compiled paper
the parameter table comes first, so these are its Tables II-V.

Known inconsistencies inside the paper, kept as printed (each table shows its own numbers):
  - city04d AA-THE-SEAN APE RMS: 509.1 in Table I, 509 in Table II;
  - city04e TS-THE-SEAN APE RMS: 51.8 in Table I, 50.9 in Table II;
  - Table III's DSEC "no SEAN" row (203.4 cm) is not the mean of Table II's ESVO2 DSEC column
    (276.9 cm), while its RPG row (2.98) is the mean of the RPG column (2.975).
"""

# Sequence keys are the paper's names (configs/sequences/*.yaml: paper_name).
SEQUENCES = ["box", "monitor", "bin", "desk", "indoor1", "indoor2", "indoor3",
             "city04a", "city04b", "city04c", "city04d", "city04e"]
DATASET_OF = {"box": "RPG", "monitor": "RPG", "bin": "RPG", "desk": "RPG",
              "indoor1": "MVSEC", "indoor2": "MVSEC", "indoor3": "MVSEC",
              "city04a": "DSEC", "city04b": "DSEC", "city04c": "DSEC", "city04d": "DSEC", "city04e": "DSEC"}

# ---------------------------------------------------------------------------------------------
# Table I (label tab:accuracy comparison): APE [cm] RMS and STD. "-" = no result in the paper.
# ---------------------------------------------------------------------------------------------
TABLE1_METHODS = ["esvo", "es-ptam", "esvo2", "ts-the-sean", "aa-the-sean"]
TABLE1_HEADERS = {"esvo": "ESVO", "es-ptam": "ES-PTAM", "esvo2": "ESVO2 w/o IMU",
                  "ts-the-sean": "TS-THE-SEAN", "aa-the-sean": "AA-THE-SEAN"}
TABLE1 = {  # seq: {method: (rms, std)}
    "box":     {"esvo": ("6.1", "2.1"), "es-ptam": ("4.1", "2.1"), "esvo2": ("4.1", "1.6"),
                "ts-the-sean": ("6.1", "1.8"), "aa-the-sean": ("3.7", "1.3")},
    "monitor": {"esvo": ("6.7", "3.4"), "es-ptam": ("2.3", "1.5"), "esvo2": ("2.8", "1.2"),
                "ts-the-sean": ("5.8", "3.1"), "aa-the-sean": ("1.7", "0.8")},
    "bin":     {"esvo": ("4.1", "1.4"), "es-ptam": ("2.6", "0.9"), "esvo2": ("2.5", "0.8"),
                "ts-the-sean": ("3.4", "1.1"), "aa-the-sean": ("2.2", "0.7")},
    "desk":    {"esvo": ("3.4", "1.2"), "es-ptam": ("2.8", "1.5"), "esvo2": ("2.5", "1.0"),
                "ts-the-sean": ("2.7", "0.9"), "aa-the-sean": ("2.2", "0.9")},
    "indoor1": {"esvo": ("15.9", "5.6"), "es-ptam": ("15.0", "6.3"), "esvo2": ("9.6", "4.9"),
                "ts-the-sean": ("10.5", "4.5"), "aa-the-sean": ("8.6", "4.4")},
    "indoor2": {"esvo": ("16.6", "5.3"), "es-ptam": ("-", "-"), "esvo2": ("14.7", "7.1"),
                "ts-the-sean": ("13.0", "5.3"), "aa-the-sean": ("11.5", "5.5")},
    "indoor3": {"esvo": ("10.2", "4.9"), "es-ptam": ("-", "-"), "esvo2": ("9.0", "4.8"),
                "ts-the-sean": ("8.2", "3.9"), "aa-the-sean": ("7.4", "3.5")},
    "city04a": {"esvo": ("139.4", "66.9"), "es-ptam": ("131.6", "72.0"), "esvo2": ("75.8", "18.5"),
                "ts-the-sean": ("109.1", "51.4"), "aa-the-sean": ("60.0", "16.5")},
    "city04b": {"esvo": ("42.9", "20.9"), "es-ptam": ("29.0", "13.2"), "esvo2": ("63.7", "24.1"),
                "ts-the-sean": ("42.0", "17.7"), "aa-the-sean": ("60.4", "21.7")},
    "city04c": {"esvo": ("798.7", "312.9"), "es-ptam": ("1184.4", "588.8"), "esvo2": ("571.1", "241.5"),
                "ts-the-sean": ("730.4", "290.3"), "aa-the-sean": ("549.2", "241.1")},
    "city04d": {"esvo": ("992.7", "393.1"), "es-ptam": ("1053.9", "349.7"), "esvo2": ("615.5", "266.7"),
                "ts-the-sean": ("833.5", "347.8"), "aa-the-sean": ("509.1", "226.7")},
    "city04e": {"esvo": ("58.1", "24.6"), "es-ptam": ("75.90", "28.6"), "esvo2": ("58.6", "20.7"),
                "ts-the-sean": ("51.8", "25.6"), "aa-the-sean": ("45.1", "17.8")},
}

# ---------------------------------------------------------------------------------------------
# Table II (label tab:MTR TTR): APE RMS [cm], TTR [%], MTR [%]; THE-SEAN cells carry the change
# against their baseline (TS-THE-SEAN vs ESVO, AA-THE-SEAN vs ESVO2 w/o IMU) as printed:
# "=0" for "== 0%", "-20" for a down arrow 20%, "+2" for an up arrow 2%.
# ---------------------------------------------------------------------------------------------
TABLE2_PAIRS = [("esvo", "ts-the-sean"), ("esvo2", "aa-the-sean")]
TABLE2_HEADERS = {"esvo": "ESVO", "ts-the-sean": "TS-THE-SEAN", "esvo2": "ESVO2 w/o IMU",
                  "aa-the-sean": "AA-THE-SEAN"}
TABLE2 = {  # seq: {method: {"ape"|"ttr"|"mtr": value or (value, printed change)}}
    "box": {"esvo": {"ape": "6.1", "ttr": "99.5", "mtr": "19.6"},
            "ts-the-sean": {"ape": ("6.1", "=0"), "ttr": ("80.0", "-20"), "mtr": ("11.6", "-41")},
            "esvo2": {"ape": "4.1", "ttr": "99.6", "mtr": "19.8"},
            "aa-the-sean": {"ape": ("3.7", "-9.7"), "ttr": ("84.1", "-16"), "mtr": ("13.5", "-32")}},
    "monitor": {"esvo": {"ape": "6.7", "ttr": "99.7", "mtr": "19.1"},
                "ts-the-sean": {"ape": ("5.8", "-13"), "ttr": ("79.2", "-20"), "mtr": ("10.0", "-48")},
                "esvo2": {"ape": "2.8", "ttr": "99.7", "mtr": "19.8"},
                "aa-the-sean": {"ape": ("1.7", "-39"), "ttr": ("79.7", "-20"), "mtr": ("15.4", "-22")}},
    "bin": {"esvo": {"ape": "4.1", "ttr": "99.5", "mtr": "19.0"},
            "ts-the-sean": {"ape": ("3.4", "-17"), "ttr": ("78.3", "-20"), "mtr": ("8.3", "-56")},
            "esvo2": {"ape": "2.5", "ttr": "100", "mtr": "19.7"},
            "aa-the-sean": {"ape": ("2.2", "-12"), "ttr": ("79.6", "-20"), "mtr": ("16.3", "-17")}},
    "desk": {"esvo": {"ape": "3.4", "ttr": "100", "mtr": "19.8"},
             "ts-the-sean": {"ape": ("2.7", "-21"), "ttr": ("73.7", "-26"), "mtr": ("19.1", "-3")},
             "esvo2": {"ape": "2.5", "ttr": "99.5", "mtr": "19.6"},
             "aa-the-sean": {"ape": ("2.2", "-12"), "ttr": ("84.7", "-15"), "mtr": ("15.2", "-23")}},
    "indoor1": {"esvo": {"ape": "15.9", "ttr": "99.9", "mtr": "19.8"},
                "ts-the-sean": {"ape": ("10.5", "-34"), "ttr": ("56.5", "-43"), "mtr": ("3.3", "-83")},
                "esvo2": {"ape": "9.6", "ttr": "100", "mtr": "19.9"},
                "aa-the-sean": {"ape": ("8.6", "-10"), "ttr": ("73.6", "-26"), "mtr": ("8.3", "-59")}},
    "indoor2": {"esvo": {"ape": "16.6", "ttr": "100", "mtr": "19.9"},
                "ts-the-sean": {"ape": ("13.0", "-26"), "ttr": ("65.6", "-35"), "mtr": ("4.3", "-78")},
                "esvo2": {"ape": "14.7", "ttr": "100", "mtr": "20"},
                "aa-the-sean": {"ape": ("11.5", "-22"), "ttr": ("74.6", "-25"), "mtr": ("8.8", "-56")}},
    "indoor3": {"esvo": {"ape": "10.2", "ttr": "99.9", "mtr": "19.1"},
                "ts-the-sean": {"ape": ("8.2", "-20"), "ttr": ("56.4", "-43"), "mtr": ("4.5", "-76")},
                "esvo2": {"ape": "9.0", "ttr": "100", "mtr": "19.9"},
                "aa-the-sean": {"ape": ("7.4", "-18"), "ttr": ("75.8", "-24"), "mtr": ("7.9", "-60")}},
    "city04a": {"esvo": {"ape": "139.4", "ttr": "94.6", "mtr": "19.9"},
                "ts-the-sean": {"ape": ("109.1", "-22"), "ttr": ("82.1", "-13"), "mtr": ("10.0", "-50")},
                "esvo2": {"ape": "75.8", "ttr": "100", "mtr": "19.9"},
                "aa-the-sean": {"ape": ("60.0", "-21"), "ttr": ("91.1", "-9"), "mtr": ("12.1", "-39")}},
    "city04b": {"esvo": {"ape": "42.9", "ttr": "94.5", "mtr": "19.6"},
                "ts-the-sean": {"ape": ("42.0", "-2"), "ttr": ("75.1", "-21"), "mtr": ("10.6", "-46")},
                "esvo2": {"ape": "63.7", "ttr": "94.9", "mtr": "19.8"},
                "aa-the-sean": {"ape": ("60.4", "-5"), "ttr": ("81.4", "-14"), "mtr": ("10.7", "-46")}},
    "city04c": {"esvo": {"ape": "798.7", "ttr": "94.0", "mtr": "19.8"},
                "ts-the-sean": {"ape": ("730.4", "-9"), "ttr": ("84.1", "-11"), "mtr": ("12.7", "-36")},
                "esvo2": {"ape": "571.1", "ttr": "94.0", "mtr": "19.9"},
                "aa-the-sean": {"ape": ("549.2", "-4"), "ttr": ("80.5", "-4"), "mtr": ("12.6", "-37")}},
    "city04d": {"esvo": {"ape": "992.7", "ttr": "93.9", "mtr": "19.9"},
                "ts-the-sean": {"ape": ("833.5", "-16"), "ttr": ("82.3", "-12"), "mtr": ("8.3", "-58")},
                "esvo2": {"ape": "615.5", "ttr": "93.9", "mtr": "19.9"},
                "aa-the-sean": {"ape": ("509", "-17.3"), "ttr": ("95.7", "+2"), "mtr": ("11.3", "-43")}},
    "city04e": {"esvo": {"ape": "58.1", "ttr": "97.8", "mtr": "19.5"},
                "ts-the-sean": {"ape": ("50.9", "-11"), "ttr": ("87.3", "-12"), "mtr": ("11.0", "-44")},
                "esvo2": {"ape": "58.6", "ttr": "97.7", "mtr": "19.8"},
                "aa-the-sean": {"ape": ("45.1", "-23"), "ttr": ("94.7", "-3"), "mtr": ("14.9", "-25")}},
}
# Section V-B, text under Table II: average improvement over all sequences (percent, decrease).
TABLE2_TEXT_MEAN_CHANGE = {"ts-the-sean": {"ttr": "-23", "mtr": "-51"},
                           "aa-the-sean": {"ttr": "-16", "mtr": "-38"}}

# ---------------------------------------------------------------------------------------------
# Table III (label tab:ablation): AA-THE-SEAN with mapping / tracking SEAN switched on or off,
# RPG and DSEC (values as printed; APE RMS [cm], TTR and MTR [%]).
# Keys: the --sean scope of `the_sean_bench run` (none, map, track, both).
# ---------------------------------------------------------------------------------------------
TABLE3_SCOPES = ["none", "map", "track", "both"]
TABLE3_SWITCHES = {"none": (False, False), "map": (True, False), "track": (False, True), "both": (True, True)}
TABLE3 = {
    "RPG": {"none": ("2.98", "99.7", "19.7"), "map": ("2.55", "98.86", "15.49"),
            "track": ("2.68", "79.63", "19.89"), "both": ("2.45", "82.03", "15.1")},
    "DSEC": {"none": ("203.4", "96.6", "19.9"), "map": ("167.7", "96.24", "12.46"),
             "track": ("186.7", "87.16", "18.95"), "both": ("168.6", "90.74", "12.24")},
}

# ---------------------------------------------------------------------------------------------
# Table IV (label tab:cost): operations per module of AA-THE-SEAN and their proportions.
# Keys are the modules of ops.csv; the paper has no SEAN forward column.
# ---------------------------------------------------------------------------------------------
TABLE4_MODULES = ["ts", "aa", "tracking", "mapping", "sean_forward", "sean_backprop"]
TABLE4_HEADERS = {"ts": "TS", "aa": "AA", "tracking": "Tracking", "mapping": "Mapping",
                  "sean_forward": "SEAN fwd", "sean_backprop": "SEAN BP"}
TABLE4_OPS_M = {"ts": "39", "aa": "63", "tracking": "1800", "mapping": "2600", "sean_backprop": "69",
                "sum": "4571"}
TABLE4_PROPORTION = {"ts": "0.8", "aa": "1.4", "tracking": "39.4", "mapping": "56.9", "sean_backprop": "1.5",
                     "sum": "100"}


def num(s):
    """Float of a printed paper value; None for '-'."""
    if s is None or s == "-":
        return None
    return float(s)


def change_value(printed):
    """Signed percent of a printed change ('=0' -> 0.0, '-9.7' -> -9.7, '+2' -> 2.0)."""
    return float(printed.lstrip("="))
